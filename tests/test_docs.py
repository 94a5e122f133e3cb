# SPDX-License-Identifier: Apache-2.0
"""ctest docs: every runnable block of README.md and docs/*.md is run, and what it prints
is compared with what the page says it prints (issue 24: a doc that drifts from the
program fails the suite).

usage: test_docs.py BUILD_DIR SOURCE_DIR [PAGE.md ...]   (default: README.md docs/*.md)

A fenced block's info string says what the block is (the first word stays the
language, so the page renders as before):

    ```sh run              run it; it must exit 0
    ```sh run exit=3       ... and exit 3
    ```sh run setup        the README's set-up lines: SETUP_STAND_INS below replace the
                           commands that install, configure, build or run the suite
    ```sh run table        ... and the markdown table after the block is what it prints
    ```sh usage            a synopsis: each `build/shadecast SUB` line names exactly the
                           options (and the choices) that `shadecast SUB --help` lists
    ```python run          run it; a page's Python blocks share one interpreter, in order
                           (before its shell blocks: they use the repository's files only)
    ```json run            a scene: `shadecast info -` reads it from standard input
    ```json run path=P     ... written to P (its mesh paths relative to P), `shadecast info P`
    ```cpp file=PATH       the block is the repository's PATH word for word (another block
    ```cmake file=PATH     of the page builds and runs it)
    ```sh skip: WHY        not run here, and why (root, a cluster: what runs it instead)
    ```text output         right after a run block: what it prints (stdout and stderr)

An expected output or table matches when, line by line, after runs of white space are
made one space: `...` in a line matches any text; a line that is only `...` matches any
number of lines; a number written `~1.23` is a measurement (a time, a speed, a figure
from a benchmark) and matches any number; a number written `≈1.23e-05` comes from
another program that compiles itself for the host CPU (Mesa's llvmpipe) and matches a
number within a factor of 2 of it (issue 30). Everything else is compared as text: the
digits the page shows are the digits the program prints, on every CPU.

Blocks of the languages in NEEDS_MARKER without one of the markers fail the test, so a
new example cannot be left out by accident. Each page runs in its own copy of the
source tree (outputs never land in the checkout) with `build` the built tree and HOME a
fresh folder; Python runs with PYTHONPATH=build/python, as docs/python.md says. What the
commands write goes under out/ (so a reader following the docs can delete one folder):
anything else new in the copy fails the page, as does docs/showcase.png differing from a
fresh render of scenes/showcase.json (ShowcaseImage)."""

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

BUILD = os.path.abspath(sys.argv[1])
SOURCE = os.path.abspath(sys.argv[2])
PAGES = sys.argv[3:] or ["README.md"] + sorted(
    os.path.join("docs", f) for f in os.listdir(os.path.join(SOURCE, "docs")) if f.endswith(".md"))

# SHADECAST_DOCS_PIN=below-native (ctest docs_pinned): every block runs with Embree and
# the shading kernels pinned one ISA below this CPU's own (SHADECAST_ISA: avx2 on an
# AVX-512 machine, sse4.2 on an AVX2 one), so that the digits on the pages are shown
# to be the same on another kind of CPU (issue 30).
def isa_below_native():
    with open("/proc/cpuinfo") as f:
        flags = set(next((l for l in f if l.startswith("flags")), "").split())
    if {"avx512f", "avx512cd", "avx512dq", "avx512bw", "avx512vl"} <= flags:
        return "avx2"
    return "sse4.2" if "avx2" in flags else "sse2"


if os.environ.get("SHADECAST_DOCS_PIN") == "below-native":
    os.environ["SHADECAST_ISA"] = isa_below_native()
    print(f"SHADECAST_ISA={os.environ['SHADECAST_ISA']}: every block pinned below this CPU's own ISA", flush=True)

NEEDS_MARKER = {"sh", "bash", "python", "cpp", "cmake", "json"}
MARKERS = {"run", "usage", "skip", "skip:", "output"}

# The set-up lines (`sh run setup`) install packages, configure, build and run the suite:
# the test runs inside that suite on a built tree, so each is replaced by what checks it
# without doing it again. (pattern, stand-in, what the stand-in checks)
SETUP_STAND_INS = [
    (r"\./scripts/install-deps\.sh", "./scripts/install-deps.sh --check",
     "every package the script installs is installed; it installs nothing"),
    (r"cmake -S \. -B build(?![\w-])", "test -f build/CMakeCache.txt", "the tree is configured"),
    (r"cmake --build build(?![\w-])( -j\"\$\(nproc\)\")?", "test -x build/shadecast", "the tree is built"),
    (r"ctest (?=--test-dir build\b)", "ctest -N ", "ctest accepts the command line (-N lists the tests; "
     "running them here would run this test inside itself)"),
]

FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.S | re.M)
NUMBER = r"[-+]?(?:\d[\d,]*\.?\d*|\.\d+)(?:e[-+]?\d+)?"


class Block:
    def __init__(self, page, line, info, text, end):
        words = info.split()
        self.page, self.line, self.text, self.end = page, line, text, end
        self.lang = words[0] if words else ""
        self.words = words[1:]
        self.options = dict(w.split("=", 1) for w in self.words if "=" in w)
        self.output = None  # the `text output` block after it
        self.table = None   # the markdown table after it (`table`)

    def has(self, word):
        return word in self.words

    def where(self):
        return f"{self.page}:{self.line}"


def read_blocks(page):
    with open(os.path.join(SOURCE, page)) as f:
        text = f.read()
    blocks = []
    for m in FENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        blocks.append(Block(page, line, m.group(1).strip(), m.group(2), m.end()))
    for i, b in enumerate(blocks):
        after = blocks[i + 1] if i + 1 < len(blocks) else None
        if b.has("run") and after and after.lang == "text" and after.has("output"):
            b.output = after.text
        if b.has("table"):
            rows = re.search(r"((?:^\|.*\n)+)", text[b.end:], re.M)
            b.table = rows.group(1) if rows else ""
    return blocks


def normalise(line):
    return " ".join(line.split())


TOLERANCE = 2  # a `≈` figure: within this factor of the page's


def line_pattern(expected):
    """A regular expression for one expected line (the rules in the docstring); each `≈`
    figure becomes a group, which within_tolerance() then checks."""
    parts = re.split(r"(\.\.\.|[~≈]" + NUMBER + ")", normalise(expected))
    out = []
    for p in parts:
        if p == "...":
            out.append(".*?")
        elif p.startswith("~") and re.fullmatch("~" + NUMBER, p):
            out.append(NUMBER)
        elif p.startswith("≈") and re.fullmatch("≈" + NUMBER, p):
            out.append("(" + NUMBER + ")")
        else:
            out.append(re.escape(p))
    return "".join(out)


def within_tolerance(expected, match):
    """Whether the numbers a line's `≈` groups caught are within TOLERANCE of the page's."""
    wanted = [float(w.replace(",", "")) for w in re.findall("≈(" + NUMBER + ")", normalise(expected))]
    for want, got in zip(wanted, (float(g.replace(",", "")) for g in match.groups())):
        if not (want / TOLERANCE <= got <= want * TOLERANCE if want > 0 else got == want):
            return False
    return True


def matches(expected, actual):
    """None when the actual text matches the expected one, else why not."""
    pattern = []
    for line in expected.strip("\n").split("\n"):
        pattern.append(r"(?:[^\n]*\n)*?" if normalise(line) == "..." else line_pattern(line) + r"\n")
    got = "".join(normalise(l) + "\n" for l in actual.strip("\n").split("\n"))
    m = re.fullmatch("".join(pattern), got, re.S)
    if m and within_tolerance(expected, m):
        return None
    return f"expected:\n{expected}\ngot:\n{actual}"


def table_rows(markdown):
    """The body rows of a markdown table (header and rule left out), cells stripped."""
    rows = [l for l in markdown.strip().split("\n") if l.startswith("|")]
    return [[c.strip() for c in r.strip().strip("|").split("|")] for r in rows[2:]]


def table_mismatch(expected, actual):
    want, got = table_rows(expected), table_rows("\n".join(l for l in actual.split("\n") if l.startswith("|")))
    if len(want) != len(got):
        return f"the page's table has {len(want)} rows, the command printed {len(got)}:\n{actual}"
    def cell_matches(a, b):
        m = re.fullmatch(line_pattern(a), normalise(b))
        return m is not None and within_tolerance(a, m)
    differ = [f"  page:    | {' | '.join(w)} |\n  printed: | {' | '.join(g)} |" for w, g in zip(want, got)
              if len(w) != len(g) or any(not cell_matches(a, b) for a, b in zip(w, g))]
    return "rows differ:\n" + "\n".join(differ) if differ else None


def copy_tree(dest):
    """The source tree, without the build or git folders, with `build` the built tree."""
    def ignore(folder, names):
        return [n for n in names if folder == SOURCE and (n.startswith("build") or n == ".git")]
    shutil.copytree(SOURCE, dest, ignore=ignore, symlinks=True)
    os.symlink(BUILD, os.path.join(dest, "build"))
    os.makedirs(os.path.join(dest, "home"))


def environment(root):
    env = dict(os.environ)
    env.update(HOME=os.path.join(root, "home"), PYTHONPATH=os.path.join(root, "build", "python"),
               MPLBACKEND="Agg", LC_ALL="C.UTF-8", COLUMNS="100")
    return env


def with_stand_ins(script):
    for pattern, stand_in, _ in SETUP_STAND_INS:
        script = re.sub(pattern, stand_in, script)
    return script


def run_shell(block, root):
    script = with_stand_ins(block.text) if block.has("setup") else block.text
    return subprocess.run(["bash", "-e", "-o", "pipefail", "-c", script], cwd=root, env=environment(root),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)


def run_scene(block, root):
    path = block.options.get("path", "-")
    if path != "-":
        with open(os.path.join(root, path), "w") as f:
            f.write(block.text)
    return subprocess.run([os.path.join(root, "build", "shadecast"), "info", path],
                          input=block.text if path == "-" else None, cwd=root,
                          env=environment(root), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=600)


# A page's Python blocks run in one interpreter, each after a line that says which, so
# that each block's output can be told from the next one's.
PYTHON_DRIVER = """
import json, sys, traceback
blocks = json.load(open(sys.argv[1]))
ns = {"__name__": "__main__"}
for i, (where, code) in enumerate(blocks):
    print(f"\\0block {i}", flush=True)
    try:
        exec(compile(code, where, "exec"), ns)
    except BaseException:
        traceback.print_exc(file=sys.stdout)
        print(f"\\0failed {i}", flush=True)
        break
    sys.stdout.flush(); sys.stderr.flush()
"""


def run_python(blocks, root):
    """{block index: (output, ok)} for a page's Python blocks, run in order."""
    source = os.path.join(root, "home", "blocks.json")
    with open(source, "w") as f:
        json.dump([[b.where(), b.text] for b in blocks], f)
    driver = os.path.join(root, "home", "driver.py")
    with open(driver, "w") as f:
        f.write(PYTHON_DRIVER)
    p = subprocess.run([sys.executable, "-u", driver, source], cwd=root, env=environment(root),
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    results, failed = {}, set(int(n) for n in re.findall(r"\0failed (\d+)", p.stdout))
    for chunk in p.stdout.split("\0block ")[1:]:
        index, _, output = chunk.partition("\n")
        output = re.sub(r"\0failed \d+\n?", "", output)
        results[int(index)] = (output, int(index) not in failed and p.returncode == 0)
    return results


def help_options(sub):
    """{option name: set of choices or None} of `shadecast SUB --help` (SUB "" for the top)."""
    args = [os.path.join(BUILD, "shadecast")] + ([sub] if sub else []) + ["--help"]
    text = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=True).stdout
    options = {}
    for line in text.split("\n"):
        m = re.match(r"\s+((?:-[\w-]+,?)+)(.*)", line)
        if not m:
            continue
        names = m.group(1).rstrip(",").split(",")
        choices = re.search(r":\{([^}]*)\}", m.group(2))
        if "--help" in names:
            continue
        group = frozenset(names)
        options[group] = set(choices.group(1).split(",")) if choices else None
    return options


def usage_mismatches(block):
    """What a synopsis block says that `--help` does not, or leaves out."""
    problems = []
    entries, current = {}, None  # a command's lines, all of its synopses together
    for line in block.text.split("\n"):
        m = re.match(r"build/shadecast(?: (\w+))?", line)
        if m:
            current = m.group(1) or ""
        if current is not None:
            entries[current] = entries.get(current, "") + " " + line.split("#")[0]
    for sub, text in entries.items():
        shown = {}
        for m in re.finditer(r"(?<![\w-])(--?[a-z][\w-]*)(?: ([\w,|]+\|[\w,|]+))?", text):
            shown[m.group(1)] = set(m.group(2).split("|")) if m.group(2) and "|" in m.group(2) else None
        known = help_options(sub) if sub else {frozenset({"--version"}): None}
        for group, choices in known.items():
            named = [n for n in group if n in shown]
            if not named:
                problems.append(f"shadecast {sub}: {'/'.join(sorted(group))} is in --help, not in the synopsis")
            elif choices is not None and shown[named[0]] is not None and shown[named[0]] != choices:
                problems.append(f"shadecast {sub} {named[0]}: the synopsis says {sorted(shown[named[0]])}, "
                                f"--help {sorted(choices)}")
        for name in shown:
            if not any(name in g for g in known):
                problems.append(f"shadecast {sub}: {name} is in the synopsis, not in --help")
    return problems


def check_block(block, root, python_results, python_index):
    """None when the block does what its page says, else what went wrong."""
    if block.lang in ("sh", "bash") and block.has("usage"):
        problems = usage_mismatches(block)
        return "\n".join(problems) if problems else None
    if "file" in block.options:
        with open(os.path.join(SOURCE, block.options["file"])) as f:
            return None if f.read() == block.text else f"differs from {block.options['file']}"
    if not block.has("run"):
        return None
    if block.lang == "python":
        output, ok = python_results.get(python_index[block], ("(not reached)", False))
        status = 0 if ok else 1
    else:
        p = run_scene(block, root) if block.lang == "json" else run_shell(block, root)
        output, status = p.stdout, p.returncode
    want = int(block.options.get("exit", 0))
    if status != want:
        return f"exit status {status}, the page says {want}; it printed:\n{output}"
    if block.output is not None:
        return matches(block.output, output)
    if block.table is not None:
        return table_mismatch(block.table, output)
    return None


def tree_files(root):
    """Every file and folder under root, relative to it (the build link not followed)."""
    out = set()
    for folder, dirs, files in os.walk(root):
        rel = os.path.relpath(folder, root)
        dirs[:] = [d for d in dirs if not (rel == "." and d in ("build", "home"))]
        out.update(os.path.normpath(os.path.join(rel, n)) for n in dirs + files)
    return out


# Where following the docs may write (issue 32 item 8): the examples' own folder. The
# scenes a page asks to be saved (```json run path=P) are its files too.
OUTPUT_FOLDER = "out"


def strays(before, after, blocks):
    """What the page's commands made outside OUTPUT_FOLDER."""
    saved = {os.path.normpath(b.options["path"]) for b in blocks if b.lang == "json" and "path" in b.options}
    return sorted(p for p in after - before
                  if p != OUTPUT_FOLDER and not p.startswith(OUTPUT_FOLDER + os.sep) and p not in saved)


def check_page(page):
    """(blocks checked, problems) of one page, run in its own copy of the tree: each block
    where the page says, and nothing written outside out/."""
    blocks = read_blocks(page)
    problems = []
    for b in blocks:
        if b.lang in NEEDS_MARKER and not (set(b.words) & MARKERS or "file" in b.options):
            problems.append(f"{b.where()}: a ```{b.lang} block with no marker (run, usage, file=, skip: why)")
        if b.has("skip") or b.has("skip:"):
            if len(b.words) < 2:
                problems.append(f"{b.where()}: skip without a reason")
    with tempfile.TemporaryDirectory(prefix="shadecast-docs-") as tmp:
        root = os.path.join(tmp, "tree")
        copy_tree(root)
        before = tree_files(root)
        python_blocks = [b for b in blocks if b.lang == "python" and b.has("run")]
        python_index = {b: i for i, b in enumerate(python_blocks)}
        python_results = run_python(python_blocks, root) if python_blocks else {}
        checked = 0
        for b in blocks:
            why = check_block(b, root, python_results, python_index)
            checked += b.has("run") or b.has("usage") or "file" in b.options
            if why:
                problems.append(f"{b.where()}: ```{b.lang} {' '.join(b.words)}\n{b.text}--> {why}")
        left = strays(before, tree_files(root), blocks)
        if left:
            problems.append(f"{page}: its commands wrote outside {OUTPUT_FOLDER}/ (the examples' folder): "
                            + ", ".join(left))
    return checked, problems


class Docs(unittest.TestCase):
    def test_every_page(self):
        total = 0
        for page in PAGES:
            with self.subTest(page=page):
                checked, problems = check_page(page)
                total += checked
                print(f"{page}: {checked} blocks checked", flush=True)
                self.assertEqual(problems, [], "\n\n".join(problems))
        self.assertGreater(total, 0)


class ShowcaseImage(unittest.TestCase):
    """The README's picture is what the README's command makes: docs/showcase.png has the
    codes of a fresh `render scenes/showcase.json` preview, every pixel exactly (it had
    drifted by one code on 9 pixels). After a change that moves the picture on purpose,
    regenerate it with the command in the failure message."""

    def test_docs_showcase_png_is_a_fresh_render(self):
        import numpy as np
        import OpenImageIO as oiio

        def codes(path):
            image = oiio.ImageBuf(path)
            self.assertFalse(image.has_error, image.geterror())
            return np.asarray(image.get_pixels(oiio.UINT8))[:, :, :3].astype(int)

        with tempfile.TemporaryDirectory() as tmp:
            fresh = os.path.join(tmp, "showcase.png")
            p = subprocess.run([os.path.join(BUILD, "shadecast"), "render", "scenes/showcase.json", "-o", fresh,
                                "--quiet"], cwd=SOURCE, capture_output=True, text=True, timeout=600)
            self.assertEqual(p.returncode, 0, p.stderr)
            want, got = codes(os.path.join(SOURCE, "docs", "showcase.png")), codes(fresh)
        self.assertEqual(want.shape, got.shape)
        differ = np.argwhere(np.abs(want - got).max(axis=2) > 0)
        self.assertEqual(len(differ), 0, f"docs/showcase.png differs from a fresh render at {len(differ)} pixels "
                         f"(first at row, column {differ[:3].tolist()}); regenerate it with: build/shadecast render "
                         "scenes/showcase.json -o docs/showcase.png")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
