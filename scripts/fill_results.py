"""Paste the tables ``make results`` printed (out/results/NAME.txt) into docs/results.md and docs/bodies.md.

    .venv/bin/python scripts/fill_results.py [--check]

Each evaluate command in those pages is followed by its figure and a plain code block holding
what it printed; that block is replaced by the command's output file, and the ``# N s`` comment
at the end of the command by the time the output reports ("N episodes in T s"). A command is
recognised by the ``--out docs/results/NAME.json`` it writes. With ``--check`` nothing is
written; the exit status is 1 if a page would change.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / "docs" / "results.md", ROOT / "docs" / "bodies.md"]
RESULTS = ROOT / "out" / "results"
# the output file of each command, by the JSON it writes (the Makefile's results target)
OUTPUTS = {"evaluation.json": "figure6.txt", "before_after.json": "before_after.txt",
           "kb_alone.json": "kb_alone.txt", "bodies.json": "bodies.txt"}


def fill(text: str) -> str:
    for json_name, out_name in OUTPUTS.items():
        path = RESULTS / out_name
        if not path.is_file():
            continue
        output = "\n".join(line for line in path.read_text(encoding="utf-8").rstrip("\n").split("\n")
                           if not line.startswith("wrote "))  # the files it wrote are named in the command
        m = re.search(r"(\d+) episodes in ([0-9.]+) s", output)
        seconds = f"{float(m.group(2)):.0f} s" if m else None
        # the command: ```sh ... --out docs/results/NAME.json ... ```
        cmd = re.search(r"```sh\n((?:(?!```).)*?--out docs/results/" + re.escape(json_name) + r"(?:(?!```).)*?)```",
                        text, re.S)
        if cmd is None:
            continue
        block = cmd.group(1)
        if seconds:
            lines = block.rstrip("\n").split("\n")
            last = re.sub(r"\s+# [0-9.]+ s\b[^\n]*$", "", lines[-1])
            tail = re.search(r"# [0-9.]+ s(,[^\n]*)$", lines[-1])
            lines[-1] = f"{last}      # {seconds}{tail.group(1) if tail else ''}"
            new_block = "\n".join(lines) + "\n"
            text = text[:cmd.start(1)] + new_block + text[cmd.end(1):]
            cmd = re.search(re.escape(new_block) + r"```", text)
        # the first plain code block after the command holds the output
        out = re.compile(r"\n```\n(.*?)```", re.S).search(text, cmd.end())
        if out is None:
            continue
        text = text[:out.start(1)] + output + "\n" + text[out.end(1):]
    return text


def main() -> int:
    check = "--check" in sys.argv[1:]
    changed = False
    for page in PAGES:
        old = page.read_text(encoding="utf-8")
        new = fill(old)
        if new != old:
            changed = True
            print(f"{page.relative_to(ROOT)}: {'would change' if check else 'updated'}")
            if not check:
                page.write_text(new, encoding="utf-8")
    return 1 if check and changed else 0


if __name__ == "__main__":
    sys.exit(main())
