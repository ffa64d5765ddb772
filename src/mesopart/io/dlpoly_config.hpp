// DL_POLY CONFIG files (DL_POLY Classic and 4, also written by ASE's dlp4 writer) as a starting
// configuration: levcfg 0-2 (positions; + velocities; + forces, which are read and dropped)
// and imcon 0-3 with an orthorhombic cell, or 6 (a slab periodic on x and y). The seed paper's
// users came from DL_POLY.
#pragma once
#include <string>

#include "mesopart/io/extxyz.hpp"

namespace mesopart {

/// Reads `path` into a Frame (as the extxyz reader does, for system_from_frame): atom names
/// become species names (a [[species]] of that name, or of that element); the index on the
/// name record becomes the tag (index - 1), else the record's order; velocities with
/// levcfg >= 1. The box: DL_POLY's cell centred on the origin, -L/2..L/2 on each axis, periodic
/// on every axis (on x and y with imcon 6); imcon 0 (no cell) leaves the box to the input's
/// [box] (`has_cell` false).
/// Every error is an Error whose where() is "<file>:<line>".
Frame read_dlpoly_config(const std::string& path, bool& has_cell);

}  // namespace mesopart
