// The [granular] contact laws as rows: the names users type for `normal` and `tangential`, what
// each is, the keys of [granular] it reads (with type, default, range, meaning) and the model it
// selects in the contact kernels (interactions/granular/contact_model, whose enums the batched
// kernels switch on for speed). config_granular reads [granular] from these rows; the Python API
// lists them (mesopart.styles()); a docs test checks the input reference names every law and
// key. A new law = its kernel code + one row here.
#pragma once
#include <string>
#include <vector>

#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/simulation/style_key.hpp"

namespace mesopart {

struct NormalLawRow {
  std::string name;
  std::string summary;
  NormalModel model;
  std::vector<StyleKey> keys;
  std::string default_tangential;  ///< `tangential` when the input does not say
};

struct TangentialLawRow {
  std::string name;
  std::string summary;
  TangentialModel model;
  std::vector<StyleKey> keys;
};

const std::vector<NormalLawRow>& normal_laws();
const std::vector<TangentialLawRow>& tangential_laws();

}  // namespace mesopart
