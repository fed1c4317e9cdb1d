#!/usr/bin/env python3
"""Repository check: the rules a change must keep (docs/contributing.md, "The repository check").

  python3 scripts/check_repository.py [ROOT]      check the git checkout at ROOT (default: this one)
  python3 scripts/check_repository.py --self-test plant each kind of defect in a scratch repository
                                                  and require the check to find it (and to pass on
                                                  the clean one)

Rules, over the files git tracks:
  links       a Markdown link [text](target) to a relative file that does not exist
  docs-ref    a mention of a file under docs/ (in any text file) naming one that does not exist
  machine     an absolute path of a development machine (a workspace folder, a home folder, root's
              home, a project scratch folder under /tmp) or a lock wrapper around a command
  history     a date (YYYY-MM-DD) or a clock time with UTC in any text file (data/PROVENANCE.md,
              which cites sources, excepted); in Markdown files also a commit-like hash in
              backquotes or parentheses (`1aa40bf`, (f220d05))
  outputs     a committed run output: *.err, out_*, *.log, *.tmp-*
  readme      README.md longer than 200 lines
Exit status 0 when every rule holds; 1 with one line per finding (path:line: rule: what).
"""
import os
import re
import subprocess
import sys
import tempfile

README_MAX_LINES = 200
TEXT_EXTENSIONS = {".md", ".txt", ".cpp", ".h", ".hpp", ".inc", ".c", ".py", ".sh", ".cmake", ".xml",
                   ".sbatch", ".json", ".tsv", ".csv", ".yml", ".yaml", ".html", ".js", ".css", ""}
# The patterns spell the names they look for with character classes ([o] for o), so that this file
# does not itself contain them.
MACHINE_PATTERNS = [
    (re.compile(r"(?<![\w.])/w[o]rk/"), "an absolute path of a development machine (a workspace folder)"),
    (re.compile(r"(?<![\w.])/h[o]me/[a-z_][\w-]*/"), "an absolute home-folder path"),
    (re.compile(r"(?<![\w.~])/r[o]ot/"), "an absolute path of root's home"),
    (re.compile(r"(?<![\w.])/U[s]ers/\w"), "an absolute home-folder path"),
    (re.compile(r"/t[m]p/hf-"), "a development machine's scratch path under /tmp"),
    (re.compile(r"\bfl[o]ck\b"), "a lock wrapper"),
    (re.compile(r"\bhf-(l[o]ck|qu[i]et|q3)\b"), "a development machine's command wrapper"),
    (re.compile(r"hf-build\.l[o]ck"), "a development machine's build lock"),
]
HISTORY_PATTERNS = [
    (re.compile(r"\b20\d\d-(0[1-9]|1[0-2])-(0[1-9]|[12]\d|3[01])\b"), "a date"),
    (re.compile(r"\b\d{1,2}:\d\d(:\d\d)?(\s*[-–]\s*\d{1,2}:\d\d)?\s*UTC\b"), "a clock time"),
    (re.compile(r"(?:`|\()(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,12}(?:`|\))"), "a commit hash"),
]
OUTPUT_PATTERNS = [re.compile(p) for p in (r"\.err$", r"^out_", r"\.log$", r"\.tmp-")]
MD_LINK = re.compile(r"(?<!!)\[[^\]\n]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]\n]*\]\(([^)\s]+)\)")
DOCS_REF = re.compile(r"(?<![\w./-])docs/([A-Za-z0-9_][A-Za-z0-9_./-]*)")


def tracked_files(root):
    out = subprocess.run(["git", "-C", root, "ls-files", "-z"], check=True, capture_output=True).stdout
    return [f for f in out.decode().split("\0") if f]


def is_text(root, rel):
    if os.path.splitext(rel)[1].lower() not in TEXT_EXTENSIONS:
        return False
    try:
        with open(os.path.join(root, rel), "rb") as f:
            head = f.read(8192)
    except OSError:
        return False
    return b"\0" not in head


def strip_code_fences(lines):
    """Lines of a Markdown file with fenced code blocks blanked (links are not parsed inside them)."""
    out, fenced = [], False
    for line in lines:
        if line.lstrip().startswith("```"):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else line)
    return out


def check(root):
    findings = []
    files = tracked_files(root)
    for rel in files:
        base = os.path.basename(rel)
        if any(p.search(base) for p in OUTPUT_PATTERNS):
            findings.append(f"{rel}:1: outputs: a committed run output ({base})")
        path = os.path.join(root, rel)
        if not os.path.exists(path) or not is_text(root, rel):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.read().split("\n")
        is_md = rel.endswith(".md")
        dated_ok = rel == "data/PROVENANCE.md"
        if rel == "README.md" and len(lines) - (1 if lines and lines[-1] == "" else 0) > README_MAX_LINES:
            findings.append(f"README.md:{README_MAX_LINES + 1}: readme: README.md has "
                            f"{len(lines) - 1} lines (at most {README_MAX_LINES})")
        md_lines = strip_code_fences(lines) if is_md else None
        for i, line in enumerate(lines, 1):
            for pat, what in MACHINE_PATTERNS:
                if pat.search(line):
                    findings.append(f"{rel}:{i}: machine: {what}: {line.strip()[:120]}")
            for k, (pat, what) in enumerate(HISTORY_PATTERNS):
                if dated_ok or (k == 2 and not is_md):
                    continue
                m = pat.search(line)
                if m:
                    findings.append(f"{rel}:{i}: history: {what} ({m.group(0)}): the repository "
                                    "describes the software, not the work")
            for m in DOCS_REF.finditer(line):
                target = m.group(1).rstrip(".,;:)`'\"*")
                target = target.split("#")[0]
                if not target or "*" in target or "<" in target:
                    continue
                full = os.path.join(root, "docs", target)
                if not os.path.exists(full):
                    findings.append(f"{rel}:{i}: docs-ref: docs/{target} does not exist")
            if is_md:
                for m in MD_LINK.finditer(md_lines[i - 1]):
                    target = m.group(1) or m.group(2)
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
                        continue  # a URL (http:, mailto:) or an anchor in the same page
                    target = target.split("#")[0].split("?")[0]
                    if not target:
                        continue
                    full = os.path.normpath(os.path.join(root, os.path.dirname(rel), target))
                    if not os.path.exists(full):
                        findings.append(f"{rel}:{i}: links: link target '{target}' does not exist")
    return findings


def self_test():
    """Each planted defect is found; the clean repository passes."""
    def make_repo(files):
        d = tempfile.mkdtemp(prefix="repo-check-")
        for rel, text in files.items():
            p = os.path.join(d, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w") as f:
                f.write(text)
        subprocess.run(["git", "-C", d, "init", "-q"], check=True)
        subprocess.run(["git", "-C", d, "add", "-A"], check=True)
        return d

    clean = {"README.md": "# x\n\nSee [the CLI](docs/cli.md) and docs/cli.md, `docs/figures/`.\n",
             "docs/cli.md": "# CLI\n[back](../README.md), [anchor](#cli), [web](https://example.org)\n"
                            "```\n[not a link](missing.md)\n```\n",
             "docs/" + "figures/a.txt": "x\n",
             "src/a.cpp": "// see docs/cli.md\nint main() { return 0; }\n"}
    planted = {
        "links": ("docs/cli.md", "# CLI\nSee [materials](materials.md).\n"),
        "docs-ref": ("src/a.cpp", "// see " + "docs/" + "MATH.md\n"),
        "machine": ("scripts/run.sh", "fl" + "ock x.lock make\n"),
        "machine ": ("docs/cli.md", "# CLI\nrun /" + "work/bin/tool\n"),
        # (the planted dates and times are put together here so that this file holds none)
        "history": ("docs/cli.md", "# CLI\nMeasured on 2026-" + "12-17 at 06:43 " + "UTC with main `1aa40bf`.\n"),
        "history ": ("tests/data/notes.txt", "found by the 01:24 " + "UTC run\n"),
        "outputs": ("out_q.err", "error\n"),
        "readme": ("README.md", "# x\n" + "line\n" * 210),
    }
    failures = []
    findings = check(make_repo(clean))
    if findings:
        failures.append("the clean repository fails: " + "; ".join(findings))
    for rule, (rel, text) in planted.items():
        files = dict(clean)
        files[rel] = text
        found = check(make_repo(files))
        if not any(f": {rule.strip()}: " in f for f in found):
            failures.append(f"planted '{rule.strip()}' in {rel} was not found (findings: {found})")
        else:
            print(f"self-test: planted {rule.strip():9s} in {rel}: found: "
                  f"{next(f for f in found if ': ' + rule.strip() + ': ' in f)}")
    if failures:
        print("\n".join("self-test FAILED: " + f for f in failures))
        return 1
    print(f"self-test: {len(planted)} planted defects found, the clean repository passes")
    return 0


def main(argv):
    if argv[1:2] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    findings = check(os.path.abspath(root))
    for f in findings:
        print(f)
    if findings:
        print(f"check_repository: {len(findings)} finding(s); the rules are in docs/contributing.md")
        return 1
    print("check_repository: every rule holds")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
