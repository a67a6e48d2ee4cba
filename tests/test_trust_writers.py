"""Issue 10, items 1, 2, 5, 6: nothing from outside becomes code or markup in the generated files,
and `scara-sym derive` replaces only folders it may replace (never a user's files, never the code
of another robot file without --force), atomically, with normal permissions and no leftovers."""
from __future__ import annotations

import ast
import contextlib
import html.parser
import io
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import scara_sym
from scara_sym import cli
from scara_sym.derive import output_folder, pipeline
from scara_sym.derive.equations import equations_markdown, markdown_text
from scara_sym.derive.python_writer import header_text, regenerate_command, safe_command, safe_name
from scara_sym.derive.robot_file import parse_robot, read_robot

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "generated" / "scara_tutorial"
TUTORIAL = scara_sym.default_robot_file()
#: a file name that is Python code once it lands on a line of its own
EVIL_NAME = 'x\n__import__("os").system("touch PWNED")\n#.toml'


def _run_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None) for p in sorted(folder.rglob("*"))}


def _no_derivation(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("the derivation started before the output folder was checked")

    monkeypatch.setattr(pipeline, "derive", boom)


def _one_joint_text() -> str:
    """The tutorial's file cut after its first joint: a 1-joint robot that is also named scara_tutorial."""
    text = TUTORIAL.read_text()
    first = text.index("[[joint]]")
    return text[:text.index("[[joint]]", first + 1)]


@pytest.fixture(scope="module")
def tutorial():
    """The tutorial's derivation, once (about a second)."""
    return pipeline.derive(read_robot(TUTORIAL), progress=lambda m: None)


@pytest.fixture(scope="module")
def heavier():
    """A different robot file (another sha256) of the same robot name."""
    raw = TUTORIAL.read_bytes().replace(b"mass = 0.3", b"mass = 0.5")
    spec = parse_robot(raw, source="heavier.toml")
    return pipeline.derive(spec, raw, progress=lambda m: None)


def _compiler():
    for cmd in (os.environ.get("CC"), "gcc", "cc", "clang"):
        if cmd and shutil.which(cmd):
            return cmd
    pytest.skip("no C compiler on PATH")


# -- item 1: code injection through a path ------------------------------------------------------

def test_sanitisers_keep_only_safe_characters():
    assert safe_name(EVIL_NAME) == "x___import____os__.system__touch_PWNED____.toml"
    assert safe_name("/a/b/-rf.toml") == "_rf.toml" and safe_name("..") == "_"
    assert regenerate_command("robots/arm-2.toml", "gen/arm") == "scara-sym derive robots/arm-2.toml -o gen/arm"
    assert regenerate_command("my robots/arm.toml", "o*/x-->") == "scara-sym derive arm.toml -o x--_"
    cmd = safe_command('scara-sym derive a.toml -o x*/\nint pwned;/*-->\n__import__("os")')
    assert "\n" not in cmd and "*" not in cmd and ">" not in cmd and '"' not in cmd
    head = header_text("0.1.0", EVIL_NAME, "0" * 64, "scara-sym derive\nimport os\n-o a*/b-->")
    assert ast.parse(head).body == []  # comments only
    assert all(line.startswith("# ") for line in head.splitlines())
    with pytest.raises(scara_sym.DerivationError, match="sha256"):
        header_text("0.1.0", "a.toml", "0\nimport os", "scara-sym derive")


def _preprocessed(cc: str, path: Path) -> str:
    """The C file without its comments (the preprocessor's view), includes resolved in its folder."""
    return subprocess.run([cc, "-E", "-P", "-I", str(path.parent), "-x", "c", str(path)], check=True,
                          capture_output=True, text=True).stdout


def test_a_path_of_code_runs_nothing_and_adds_nothing(tmp_path, monkeypatch):
    """The issue's example: a robot file whose name holds a line of Python, derived into a folder
    whose path holds `*/` (end of a C comment, then a declaration) and `-->` (end of the Markdown
    comment). No PWNED file appears, and every generated file is, comments aside, what the tutorial's
    committed folder holds."""
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    evil = work / EVIL_NAME
    evil.write_bytes(TUTORIAL.read_bytes())
    out = work / "o*" / "int injected_decl;" / "* -->" / "gen"
    code, _, err = _run_cli(["derive", EVIL_NAME, "-o", str(out)])
    assert code == 0, err
    robot = scara_sym.load(out, backend="interpreted")  # loading runs the module again
    assert robot.n == 4
    cached = scara_sym.load(evil, progress=lambda m: None, backend="interpreted")  # derived into the cache
    assert not list(tmp_path.rglob("PWNED")), "the file name ran as Python"
    assert cached.manifest["regenerate"].startswith("scara-sym derive ")
    assert not re.search(r"[^A-Za-z0-9._/ -]", cached.manifest["regenerate"]), cached.manifest["regenerate"]

    # Python: the same statements as the committed module (its comments are comments only)
    new = (out / "scara_tutorial.py").read_text()
    assert ast.dump(ast.parse(new)) == ast.dump(ast.parse((COMMITTED / "scara_tutorial.py").read_text()))
    assert all(line.startswith("# ") for line in new.splitlines()[:2])

    # C: compiles warning-free, and without comments is the committed code token for token
    cc = _compiler()
    for fn in ("scara_tutorial.c", "scara_tutorial.h", "scara_tutorial_embedded.c", "scara_tutorial_embedded.h",
               "scara_tutorial_selftest.c", "scara_tutorial_example.c", "scara_tutorial_test_vectors.h"):
        assert "injected_decl" not in _preprocessed(cc, out / fn), fn
        assert _preprocessed(cc, out / fn) == _preprocessed(cc, COMMITTED / fn), fn
    subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-fsyntax-only", "-I", str(out),
                    str(out / "scara_tutorial_embedded.c")], check=True)

    # Markdown: the banner comment is the first line, and closes only at its end
    md = (out / "equations.md").read_text()
    first, rest = md.split("\n", 1)
    assert first.startswith("<!-- ") and first.endswith(" -->") and first.count("-->") == 1
    assert "-->" not in rest and "<!--" not in rest
    manifest = json.loads((out / "manifest.json").read_text())
    assert not re.search(r"[^A-Za-z0-9._/ -]", manifest["regenerate"]), manifest["regenerate"]
    assert manifest["robot_source"] == safe_name(EVIL_NAME)


# -- item 2: Markdown/HTML injection in equations.md ----------------------------------------------

class _Tags(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.comments = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)

    def handle_comment(self, data):
        self.comments.append(data)


BAD_TEXT = "a|b\n# H <script>alert(1)</script> `x` $y$ & *z* [l](u)"


def test_joint_names_and_description_are_escaped_in_equations(tutorial):
    text = TUTORIAL.read_text()
    toml_bad = json.dumps(BAD_TEXT)  # a TOML basic string (same escapes)
    text = text.replace('name = "q1"', f"name = {toml_bad}", 1)
    text = re.sub(r'description = ".*"', lambda m: f"description = {toml_bad}", text, count=1)
    spec = parse_robot(text, source="bad.toml")
    assert spec.joints[0].name == BAD_TEXT and spec.description == BAD_TEXT
    d = pipeline.derive(spec, text.encode(), progress=lambda m: None, check=False)
    md = equations_markdown(d, "scara-sym derive bad.toml")
    clean = (COMMITTED / "equations.md").read_text()

    # an independent HTML parser finds the same tags and the one comment the clean file has
    bad_tags, clean_tags = _Tags(), _Tags()
    bad_tags.feed(md)
    clean_tags.feed(clean)
    assert bad_tags.tags == clean_tags.tags == ["details", "summary"]
    assert len(bad_tags.comments) == 1
    # no heading added: the lines that start with '#' are the clean file's
    heads = lambda s: [ln for ln in s.splitlines() if ln.startswith("#")]  # noqa: E731
    assert [h.split(" (")[0] for h in heads(md)] == [h.split(" (")[0] for h in heads(clean)]
    # the D-H table keeps its shape: each row 8 unescaped pipes (GFM splits cells there), 4 rows
    lines = md.splitlines()
    top = lines.index("## D-H table")
    rows = [ln for ln in lines[top + 2:top + 8] if ln.startswith("| ")]
    assert len(rows) == 5  # header + 4 joints
    for row in rows:
        assert len(re.findall(r"(?<!\\)\|", row)) == 8, row
    assert rows[1].startswith(r"| 1 (a\|b \# H &lt;script&gt;alert(1)&lt;/script&gt; \`x\` \$y\$ &amp; \*z\* \[l\](u)) |")
    # the description is one escaped paragraph: no formula, code span or emphasis survives
    desc = lines[lines.index(next(h for h in lines if h.startswith("# Closed forms"))) + 2]
    assert desc == markdown_text(BAD_TEXT) and "<" not in desc and not re.search(r"(?<!\\)[$`*|]", desc)


def test_markdown_text_leaves_plain_text_alone_and_blocks_line_starts():
    plain = "4-DOF SCARA (RRPR) of the MATLAB Robotics Toolbox tutorial, modified D-H"
    assert markdown_text(plain) == plain
    assert markdown_text("- item") == r"\- item" and markdown_text("1. first") == r"1\. first"
    assert markdown_text("=== x") == r"\=== x" and markdown_text("a\u202eb\x00c") == "abc"


# -- item 5: derive -o deletes nothing it did not write -----------------------------------------

def test_a_folder_of_user_files_is_refused_before_any_work(tmp_path, monkeypatch):
    docs = tmp_path / "mydocs"
    (docs / "sub").mkdir(parents=True)
    (docs / "thesis.txt").write_text("three years of work")
    (docs / "sub" / "notes.md").write_text("more")
    before = _snapshot(docs)
    _no_derivation(monkeypatch)
    code, _, err = _run_cli(["derive", str(TUTORIAL), "-o", str(docs)])
    assert code == 2
    assert "mydocs" in err and "'thesis.txt'" in err and "'sub/'" in err and "not a folder written by" in err
    assert _snapshot(docs) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mydocs"]


def test_the_folder_holding_the_robot_file_is_refused(tmp_path, monkeypatch):
    inner = tmp_path / "inner"
    inner.mkdir()
    (inner / "robot.toml").write_bytes(TUTORIAL.read_bytes())
    monkeypatch.chdir(inner)
    _no_derivation(monkeypatch)
    code, _, err = _run_cli(["derive", "robot.toml", "-o", "../inner"])
    assert code == 2 and "../inner" in err and "robot.toml" in err
    assert (inner / "robot.toml").read_bytes() == TUTORIAL.read_bytes()


def test_a_generated_folder_with_a_user_file_in_it_is_refused(tmp_path, tutorial):
    target = tmp_path / "scara_tutorial"
    shutil.copytree(COMMITTED, target)
    (target / "my_notes.txt").write_text("keep me")
    before = _snapshot(target)
    with pytest.raises(scara_sym.GeneratedCodeError, match="'my_notes.txt', which derive did not write"):
        pipeline.write_generated(d=tutorial, out_dir=target, progress=lambda m: None)
    assert _snapshot(target) == before


def test_a_file_and_the_current_folder_are_refused(tmp_path, tutorial, monkeypatch):
    (tmp_path / "f").write_text("x")
    with pytest.raises(scara_sym.GeneratedCodeError, match="is not a folder"):
        pipeline.check_output(tmp_path / "f", tutorial.spec)
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    with pytest.raises(scara_sym.GeneratedCodeError, match="current folder"):
        pipeline.check_output(".", tutorial.spec)


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_the_folder_gets_normal_permissions(tmp_path, tutorial, umask):
    old = os.umask(umask)
    try:
        pipeline.write_generated(tutorial, tmp_path / "new", progress=lambda m: None)
        (tmp_path / "empty").mkdir()
        pipeline.write_generated(tutorial, tmp_path / "empty", progress=lambda m: None)
    finally:
        os.umask(old)
    for name in ("new", "empty"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o777 & ~umask, name
        assert (tmp_path / name / "manifest.json").stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_symbolic_link_is_followed_and_nothing_left_behind(tmp_path, tutorial, heavier):
    real = tmp_path / "real"
    real.mkdir()
    link = tmp_path / "o_link"
    link.symlink_to(real, target_is_directory=True)
    pipeline.write_generated(tutorial, link, progress=lambda m: None)
    assert link.is_symlink() and (real / "manifest.json").is_file()
    pipeline.write_generated(heavier, link, progress=lambda m: None, force=True)  # a rewrite through the link
    assert link.is_symlink() and scara_sym.load(link, backend="interpreted").spec.text_sha256 == heavier.spec.text_sha256
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o_link", "real"]
    dangling = tmp_path / "dangling"
    dangling.symlink_to(tmp_path / "nowhere")
    with pytest.raises(scara_sym.GeneratedCodeError, match="does not exist"):
        pipeline.write_generated(tutorial, dangling, progress=lambda m: None)


def test_leftovers_of_stopped_runs_are_removed(tmp_path, tutorial):
    dead = 999_999_999  # above any pid_max: no such process
    gone = [f".x.tmp-{dead}-deadbeef", f".x.old-{dead}-0badf00d", f".x.old-{dead}"]
    kept = [f".x.tmp-{os.getpid()}-12345678",  # a run still going (this process)
            f".y.tmp-{dead}-deadbeef",  # another output's
            f".x.tmp-{dead}-deadbeef-mine"]  # not our name pattern
    for name in gone + kept:
        (tmp_path / name).mkdir()
        (tmp_path / name / "a.txt").write_text("x")
    (tmp_path / f".x.tmp-{dead}-cafecafe").write_text("a file, not a folder of ours")
    kept.append(f".x.tmp-{dead}-cafecafe")
    messages = []
    pipeline.write_generated(tutorial, tmp_path / "x", progress=messages.append)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(kept + ["x"])
    assert any(f".x.tmp-{dead}-deadbeef" in m for m in messages)


_POLLER = textwrap.dedent("""
    import os, sys, time
    path, stop = sys.argv[1], sys.argv[2]
    checks = misses = 0
    print("ready", flush=True)
    while not os.path.exists(stop):
        try:
            with open(path, "rb") as f:
                f.read(1)
        except FileNotFoundError:
            misses += 1
        checks += 1
    print(checks, misses, flush=True)
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the one-step swap is renameat2 (Linux)")
def test_a_reader_never_finds_the_folder_without_its_manifest(tmp_path, tutorial, heavier, monkeypatch):
    """Rewrites that change the content (the two robot files alternate): after every rename or removal
    the rewrite makes, manifest.json is at the target path; and another process reading it in a
    tight loop meanwhile never finds it absent."""
    target = tmp_path / "scara_tutorial"
    pipeline.write_generated(tutorial, target, progress=lambda m: None)
    probe_a, probe_b = tmp_path / "pa", tmp_path / "pb"
    probe_a.mkdir()
    probe_b.mkdir()
    if not output_folder.exchange(probe_a, probe_b):
        pytest.skip("this file system cannot exchange two folders in one step")
    steps = []

    def watched(fn):
        def call(*args, **kwargs):
            try:
                return fn(*args, **kwargs)
            finally:
                steps.append((fn.__name__, (target / "manifest.json").is_file()))
        return call

    for mod, name in ((os, "replace"), (os, "rename"), (shutil, "rmtree")):
        monkeypatch.setattr(mod, name, watched(getattr(mod, name)))
    stop = tmp_path / "stop"
    poller = subprocess.Popen([sys.executable, "-c", _POLLER, str(target / "manifest.json"), str(stop)],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert poller.stdout.readline().strip() == "ready"
        for k in range(3):  # each a real rewrite
            d = heavier if k % 2 == 0 else tutorial
            pipeline.write_generated(d, target, progress=lambda m: None, force=True)
            assert json.loads((target / "manifest.json").read_text())["robot_sha256"] == d.spec.text_sha256
    finally:
        stop.write_text("")
        checks, misses = map(int, poller.communicate(timeout=30)[0].split())
    assert steps and all(present for _, present in steps), f"manifest.json absent after a step: {steps}"
    assert checks > 100
    assert misses == 0, f"manifest.json was absent at {misses} of {checks} reads during 3 rewrites"


def test_the_two_rename_swap_where_no_exchange_exists(tmp_path, tutorial, heavier, monkeypatch):
    """Without renameat2 (another system, a file system that lacks it) the swap falls back to two
    renames: the new folder is in place and nothing is left beside it."""
    monkeypatch.setattr(output_folder, "exchange", lambda a, b: False)
    target = tmp_path / "x"
    pipeline.write_generated(tutorial, target, progress=lambda m: None)
    pipeline.write_generated(heavier, target, progress=lambda m: None, force=True)
    assert json.loads((target / "manifest.json").read_text())["robot_sha256"] == heavier.spec.text_sha256
    assert [p.name for p in tmp_path.iterdir()] == ["x"]


# -- item 6: the code of another robot file is replaced only with --force -------------------------

def test_default_output_keeps_the_code_of_another_robot_file(tmp_path, monkeypatch):
    """From a folder holding generated/scara_tutorial of the tutorial file, deriving a 1-joint file
    whose robot is also named scara_tutorial is refused, before any work; --force replaces it."""
    monkeypatch.chdir(tmp_path)
    shutil.copytree(COMMITTED, tmp_path / "generated" / "scara_tutorial")
    before = _snapshot(tmp_path / "generated")
    (tmp_path / "my_robot.toml").write_text(_one_joint_text())
    assert read_robot(tmp_path / "my_robot.toml").n == 1
    with monkeypatch.context() as m:
        _no_derivation(m)
        code, _, err = _run_cli(["derive", "my_robot.toml"])
    assert code == 2
    for part in ("generated/scara_tutorial", "scara_tutorial.toml", "my_robot.toml", "--force", "-o DIR"):
        assert part in err, (part, err)
    assert _snapshot(tmp_path / "generated") == before
    assert scara_sym.load(tmp_path / "generated" / "scara_tutorial", backend="interpreted").n == 4

    # the same file again is fine (up to date); --force replaces the other robot's code
    (tmp_path / "scara_tutorial.toml").write_bytes(TUTORIAL.read_bytes())
    assert _run_cli(["derive", "scara_tutorial.toml"])[0] == 0  # its own regenerate line: rewritten
    code, _, err = _run_cli(["derive", "scara_tutorial.toml"])
    assert code == 0 and "up to date" in err
    code, _, err = _run_cli(["derive", "my_robot.toml", "--force"])
    assert code == 0, err
    assert scara_sym.load(tmp_path / "generated" / "scara_tutorial", backend="interpreted").n == 1


def test_output_folder_of_another_robot_file_needs_force(tmp_path, tutorial, heavier):
    target = tmp_path / "out"
    pipeline.write_generated(tutorial, target, progress=lambda m: None)
    before = _snapshot(target)
    with pytest.raises(scara_sym.GeneratedCodeError, match=r"made from scara_tutorial\.toml .*--force"):
        pipeline.write_generated(heavier, target, progress=lambda m: None)
    assert _snapshot(target) == before
    code, _, err = _run_cli(["derive", str(TUTORIAL), "-o", str(target)])  # the same file: up to date
    assert code == 0 and "up to date" in err
    pipeline.write_generated(heavier, target, progress=lambda m: None, force=True)
    assert json.loads((target / "manifest.json").read_text())["robot_sha256"] == heavier.spec.text_sha256
