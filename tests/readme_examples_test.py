#!/usr/bin/env python3
"""The README's runnable examples, run as written, so that none goes stale.

Every ```sh and ```python block of README.md runs (usage synopses and
outputs are in ```text blocks, which do not):
  - the Python blocks with PYTHONPATH=build/python and Debian's interpreter,
  - the sh blocks with bash -e, the eva executable first on PATH,
each in a scratch folder that sees the repository's top-level folders
(maps/, datasets/, ...) as the repository root does; and scripts/demo.sh
from the repository (a line of its own in the README's first block).
scripts/test.sh is the command that runs this test (CI's .ci/run): it is not
run again from here. Exits 1 naming the block that failed, 0 when all ran.

    EVA_SOURCE_DIR=. EVA_BINARY=build/cli/eva EVA_BUILD_DIR=build \\
        /usr/bin/python3 tests/readme_examples_test.py
"""
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.path.abspath(os.environ.get("EVA_SOURCE_DIR", "."))
EVA = os.path.abspath(os.environ.get("EVA_BINARY", os.path.join(SOURCE, "build", "cli", "eva")))
BUILD = os.path.abspath(os.environ.get("EVA_BUILD_DIR", os.path.join(SOURCE, "build")))
# The command that runs this test: never from here.
NOT_RUN = {"scripts/test.sh"}


def blocks(readme):
    """(line, language, text) of every fenced block."""
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    for m in re.finditer(r"^```(\w*)\n(.*?)^```", text, re.S | re.M):
        yield text[:m.start()].count("\n") + 1, m.group(1), m.group(2)


def scratch_root(tmp):
    """A folder that sees the repository's top-level folders, and an empty out/."""
    for name in os.listdir(SOURCE):
        if os.path.isdir(os.path.join(SOURCE, name)) and not name.startswith((".", "build", "out")):
            os.symlink(os.path.join(SOURCE, name), os.path.join(tmp, name))
    os.mkdir(os.path.join(tmp, "out"))
    return tmp


def run(what, command, cwd, env):
    print(f"readme: {what}", file=sys.stderr, flush=True)
    r = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"readme: {what} failed (exit {r.returncode}):\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}",
              file=sys.stderr)
    return r.returncode == 0


def main():
    env = dict(os.environ, PATH=os.path.dirname(EVA) + os.pathsep + os.environ.get("PATH", ""),
               PYTHONPATH=os.path.join(BUILD, "python"), EVA_BUILD_DIR=BUILD)
    ok, ran = True, 0
    for line, language, text in blocks(os.path.join(SOURCE, "README.md")):
        if language not in ("sh", "python"):
            continue
        commands = [c for c in text.splitlines() if c.strip() and not c.startswith("#")]
        if language == "sh" and all(c.split()[0] in NOT_RUN | {"scripts/demo.sh"}
                                    for c in commands):
            for c in commands:
                if c.split()[0] == "scripts/demo.sh":
                    ok &= run(f"README.md:{line}: scripts/demo.sh", ["bash", "scripts/demo.sh"],
                              SOURCE, env)
                    ran += 1
            continue
        with tempfile.TemporaryDirectory() as tmp:
            root = scratch_root(tmp)
            if language == "python":
                command = ["/usr/bin/python3", "-c", text]
            else:
                command = ["bash", "-e", "-o", "pipefail", "-c", text]
            ok &= run(f"README.md:{line}: the {language} block", command, root, env)
            ran += 1
    print(f"readme: {ran} examples run, {'all passed' if ok else 'some failed'}", file=sys.stderr)
    return 0 if ok and ran > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
