#!/usr/bin/env python3
"""Two images side by side with a caption on each (for rendered frames of `mcnn render`).

Usage: side_by_side.py LEFT.png RIGHT.png OUT.png "left caption" "right caption"   (needs python3-pil)"""
import os
import sys

from PIL import Image, ImageDraw


def main(left, right, out, caption_left, caption_right):
    a, b = Image.open(left).convert("RGB"), Image.open(right).convert("RGB")
    gap = 10
    canvas = Image.new("RGB", (a.width + gap + b.width, max(a.height, b.height)), "white")
    canvas.paste(a, (0, 0))
    canvas.paste(b, (a.width + gap, 0))
    draw = ImageDraw.Draw(canvas)
    draw.text((10, 10), caption_left, fill="white")
    draw.text((a.width + gap + 10, 10), caption_right, fill="white")
    tmp = out + ".tmp.png"
    canvas.save(tmp)
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 6:
        raise SystemExit(__doc__)
    main(*sys.argv[1:])
