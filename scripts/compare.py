#!/usr/bin/env python3
"""Compares several `mcnn run` result folders (e.g. architectures I–IV): OUT/compare.html, OUT/mae.svg
and OUT/compare.md (final-period MAE per joint and summed, mean ± 95 % CI, change against the first folder).
Usage: compare.py OUT DIR1 DIR2 ..."""
import html
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402


def main(out, folders):
    os.makedirs(out, exist_ok=True)
    summaries = []
    for d in folders:
        path = f"{d}/summary.json"
        try:
            s = report.read_summary(path)
            s["config"]["architecture"], s["mae_mean"], s["mae_ci95"]  # the keys the comparison needs
        except (OSError, ValueError, KeyError, TypeError) as e:
            # one line, no traceback: a truncated, foreign or unreadable summary
            what = f"missing key {e}" if isinstance(e, KeyError) else str(e)
            sys.exit(f"compare: {path}: not a complete summary of `mcnn run` ({what})")
        summaries.append(s)
    labels = [f"{s['config']['architecture']} ({os.path.basename(os.path.normpath(d))})" for s, d in zip(summaries, folders)]
    report.mae_figure(summaries, labels, f"{out}/mae.svg")
    joints = len(summaries[0]["mae_mean"])
    head = "| run | " + " | ".join(f"joint {n + 1}" for n in range(joints)) + " | sum | change of sum |"
    lines = [head, "|" + "---|" * (joints + 3)]
    base = sum(summaries[0]["mae_mean"][n][-1] for n in range(joints))
    for s, label in zip(summaries, labels):
        cells = [f"{s['mae_mean'][n][-1]:.4f} ± {s['mae_ci95'][n][-1]:.4f}" for n in range(joints)]
        total = sum(s["mae_mean"][n][-1] for n in range(joints))
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {total:.4f} | {(total - base) / base * 100:+.0f} % |")
    md = "\n".join(lines) + "\n"
    with open(f"{out}/compare.md", "w") as f:
        f.write("Final-period MAE [rad], mean ± 95 % CI over repetitions\n\n" + md)
    rows = "".join("<tr>" + "".join(f"<td>{html.escape(c.strip())}</td>" for c in line.strip("|").split("|")) + "</tr>" for line in lines[2:])
    page = f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>comparison</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:2em auto}} table{{border-collapse:collapse}} td{{border:1px solid #ccc;padding:4px 10px}}</style>
</head><body><h1>Comparison</h1><p>Final-period MAE [rad], mean ± 95 % CI over repetitions.</p><table>{rows}</table>
<div>{report.inline(out, 'mae.svg')}</div></body></html>"""
    with open(f"{out}/compare.html", "w") as f:
        f.write(page)
    print(md, end="")
    print(f"wrote {out}/compare.html")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
