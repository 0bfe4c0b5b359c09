#!/usr/bin/env python3
"""Write frame INDEX of an animated GIF (composited, as a viewer shows it) as a PNG.

Usage: tools/gif_frame.py ANIMATION.gif INDEX OUT.png   (INDEX may be negative: -1 = last)
The README's pictures of the shipped models are made this way from `pydy-gen simulate
models/NAME.toml --animate NAME.gif` (needs Pillow).
"""
import sys

from PIL import Image, ImageSequence


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    gif, index, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    frames = [f.convert("RGB") for f in ImageSequence.Iterator(Image.open(gif))]
    frames[index].save(out)


if __name__ == "__main__":
    main()
