#!/usr/bin/env python3
"""Turns the PPM frames of `mcnn render` into PNG files and an animated GIF.

Usage: frames_to_animation.py FRAMES_DIR FPS   (writes FRAMES_DIR/frame_*.png and FRAMES_DIR/../scene.gif)
Needs Pillow (Debian: python3-pil, a dependency of python3-matplotlib)."""
import glob
import os
import sys

from PIL import Image


def main(frames_dir, fps):
    paths = sorted(glob.glob(os.path.join(frames_dir, "frame_*.ppm")))
    if not paths:
        raise SystemExit(f"{frames_dir}: no frame_*.ppm")
    images = []
    for p in paths:
        im = Image.open(p).convert("RGB")
        im.save(p[:-4] + ".png")
        os.remove(p)
        images.append(im.convert("P", palette=Image.ADAPTIVE, colors=128))
    gif = os.path.join(os.path.dirname(os.path.abspath(frames_dir)), "scene.gif")
    tmp = gif + ".tmp.gif"
    images[0].save(tmp, save_all=True, append_images=images[1:], duration=int(round(1000.0 / fps)), loop=0, optimize=True)
    os.replace(tmp, gif)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    main(sys.argv[1], float(sys.argv[2]))
