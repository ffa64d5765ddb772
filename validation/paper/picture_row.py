#!/usr/bin/python3
"""Pictures side by side, each with a caption under it, as one PNG (Figs. 2, 8 and 9).

Usage: picture_row.py OUT.png [--title TEXT] [--dpi 100] IMAGE CAPTION [IMAGE CAPTION ...]

Each picture keeps its pixels (no resampling but the one imshow does to fit the equal-width
columns); the row is as tall as the tallest picture plus the captions.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out")
    ap.add_argument("--title")
    ap.add_argument("--dpi", type=int, default=100)
    ap.add_argument("pairs", nargs="+", help="IMAGE CAPTION ...")
    args = ap.parse_args()
    if len(args.pairs) % 2:
        ap.error("expected IMAGE CAPTION pairs")
    images = [mpimg.imread(p) for p in args.pairs[0::2]]
    captions = args.pairs[1::2]
    w = max(im.shape[1] for im in images)
    h = max(im.shape[0] for im in images)
    caption_px = 60 + (40 if args.title else 0)
    fig = plt.figure(figsize=(len(images) * w / args.dpi, (h + caption_px) / args.dpi),
                     dpi=args.dpi)
    top = 1 - (40 / (h + caption_px) if args.title else 0)
    bottom = 60 / (h + caption_px)
    for k, (im, cap) in enumerate(zip(images, captions)):
        ax = fig.add_axes([k / len(images), bottom, 1 / len(images), top - bottom])
        ax.imshow(im, interpolation="antialiased")
        ax.set_axis_off()
        fig.text((k + 0.5) / len(images), bottom * 0.5, cap, ha="center", va="center",
                 fontsize=min(11, w / 42))    # small pictures (quick mode): captions fit
    if args.title:
        fig.text(0.5, 1 - 20 / (h + caption_px), args.title, ha="center", va="center",
                 fontsize=12)
    fig.savefig(args.out, dpi=args.dpi, facecolor="white")
    print(f"picture_row.py: wrote {args.out} ({len(images)} pictures)")


if __name__ == "__main__":
    main()
