"""``glfx check``, ``glfx grade`` and ``glfx assignment``: argument parsing and the top level.

``glfx/cli.py`` hands these commands to :func:`check_main`, :func:`grade_main` and
:func:`assignment_main`; ``python -m glfx.grading.cli COMMAND ...`` does the same (the
Gradescope ``run_autograder`` script uses it).

    glfx check ASSIGNMENT_DIR                      public tests, images and an HTML report
    glfx grade SUBMISSION_DIR --assignment NAME --results results.json
    glfx grade --package NAME [--out DIR]          the Gradescope autograder zip
    glfx grade --calibrate NAME                    each function test's band against correct formulations
    glfx grade --list                              the assignments
    glfx grade --batch DIR --assignment NAME --jobs N
    glfx assignment export NAME DIR                the student folder
    glfx assignment list | use DIR | edition OUT [--from DIR]
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
from pathlib import Path

from . import registry

BUNDLE_ENV = "GLFX_GRADING_BUNDLE"


def _err(prog, msg) -> int:
    print(f"{prog}: error: {msg}", file=sys.stderr)
    return 2


def infer_assignment(folder) -> str:
    """The assignment whose student file is in ``folder``; ValueError if none or several."""
    folder = Path(folder)
    if not folder.exists():
        raise ValueError(f"{folder} does not exist: give the folder that holds your assignment file")
    if not folder.is_dir():
        raise ValueError(f"{folder} is a file, not a folder: give the folder that holds your assignment file")
    hits = [a.name for a in registry.ASSIGNMENTS.values() if (folder / a.student_file).is_file()]
    if len(hits) != 1:
        what = "no assignment file" if not hits else f"files of several assignments ({', '.join(hits)})"
        raise ValueError(f"{folder} holds {what}; say which with --assignment NAME "
                         f"(known: {', '.join(registry.ASSIGNMENTS)})")
    return hits[0]


# ----------------------------------------------------------------------------- check

def check_main(argv) -> int:
    """``glfx check ASSIGNMENT_DIR``: run the public tests on the student's file there."""
    ap = argparse.ArgumentParser(prog="glfx check", description="Run an assignment's public tests on your file, "
                                 "print points per test and write images and an HTML report.")
    ap.add_argument("folder", metavar="ASSIGNMENT_DIR", help="the folder with your file (and tests.toml)")
    ap.add_argument("--assignment", help="which assignment (default: from the file in the folder)")
    ap.add_argument("--out", help="report folder (default ASSIGNMENT_DIR/check)")
    ap.add_argument("--timeout", type=float, help="seconds per test (default: from tests.toml)")
    ap.add_argument("--no-report", action="store_true", help="print the table only")
    ap.add_argument("--only", metavar="TEXT", help="run only the tests whose name contains TEXT")
    ap.add_argument("--watch", action="store_true", help="run again whenever your file is saved (Ctrl-C stops)")
    args = ap.parse_args(argv)
    if args.watch:
        from ..live.watch import watch
        try:
            a = registry.get(args.assignment or infer_assignment(args.folder))
        except ValueError as e:
            return _err("glfx check", e)
        return watch(lambda: _check_once(args), [Path(args.folder) / a.student_file])
    return _check_once(args)


def _check_once(args) -> int:
    from . import grader as gr, report
    folder = Path(args.folder)
    try:
        name = args.assignment or infer_assignment(folder)
        a = registry.get(name)
        g = gr.Grader(a, gr.sources(a, student_dir=folder, include_hidden=False), detail=True,
                      keep_images=not args.no_report, timeout_s=args.timeout, only=args.only)
    except ValueError as e:
        return _err("glfx check", e)
    rep = g.grade(folder)
    print(report.table(rep))
    if not args.no_report:
        page = report.write_html(rep, Path(args.out) if args.out else folder / "check")
        print(f"Report: {page}")
    return 0 if all(r.passed for r in rep.results) and rep.compiled else 1


# ----------------------------------------------------------------------------- grade

def _grade_parser():
    ap = argparse.ArgumentParser(prog="glfx grade", description="The autograder: grade a submission into "
                                 "Gradescope's results.json, grade a folder of submissions, or build the zip.")
    ap.add_argument("submission", nargs="?", metavar="SUBMISSION_DIR", help="folder with the student's file")
    ap.add_argument("--assignment", help="assignment name (see --list)")
    ap.add_argument("--results", help="results.json to write (default: print it)")
    ap.add_argument("--bundle", help=f"grading bundle folder (default ${BUNDLE_ENV}; else this checkout's tests)")
    ap.add_argument("--hidden-dir", help="folder of hidden tests, <dir>/<name>/tests.toml (default grading/hidden)")
    ap.add_argument("--public-only", action="store_true", help="run the public tests only")
    ap.add_argument("--timeout", type=float, help="seconds per test, overriding the test files")
    ap.add_argument("--package", metavar="NAME", help="build the Gradescope autograder zip of NAME")
    ap.add_argument("--calibrate", metavar="NAME", help="measure NAME's correct formulations (grading/hidden/NAME/"
                    "correct/) on every function test and print each band beside the one they need")
    ap.add_argument("--out", default=".", help="where --package writes the zip (default: here)")
    ap.add_argument("--list", action="store_true", help="list the assignments")
    ap.add_argument("--batch", metavar="DIR", help="grade every submission folder in DIR")
    ap.add_argument("--jobs", type=int, default=1, help="workers for --batch (default 1)")
    ap.add_argument("--results-dir", help="where --batch writes results (default DIR/../results)")
    return ap


def _sources(args, a):
    from . import grader as gr
    bundle = args.bundle or os.environ.get(BUNDLE_ENV)
    src = gr.sources(a, bundle=bundle, hidden_root=args.hidden_dir, include_hidden=not args.public_only)
    if src.hidden is None and not args.public_only:
        print(f"glfx grade: warning: no hidden tests found for {a.name}, so only the public tests are scored; "
              "run from a glfx checkout (grading/hidden/), or pass --bundle, --hidden-dir or --public-only",
              file=sys.stderr)
    return src


def _list() -> int:
    for a in registry.ASSIGNMENTS.values():
        hidden = "hidden tests: yes" if a.hidden_tests() else "hidden tests: not here"
        print(f"{a.name:<14} {a.title}\n{'':<14} file {a.student_file} -> chunk {a.chunk}; {hidden}")
    return 0


def _package(args) -> int:
    from . import gradescope
    from .sandbox import Sandbox
    try:
        z = gradescope.package(args.package, args.out, Sandbox(), hidden_root=args.hidden_dir)
    except (ValueError, FileNotFoundError) as e:
        return _err("glfx grade --package", e)
    print(f"Gradescope autograder: {z}")
    return 0


def _calibrate(args) -> int:
    from . import calibrate
    from .sandbox import Sandbox
    try:
        rows = calibrate.measure(args.calibrate, Sandbox(), hidden_root=args.hidden_dir,
                                 include_hidden=not args.public_only)
    except (ValueError, FileNotFoundError, RuntimeError) as e:
        return _err("glfx grade --calibrate", e)
    print(calibrate.table(rows))
    short = [r.test for r in rows if r.band < r.suggested]
    print(f"margin {calibrate.MARGIN:g}x the worst error beyond each test's input_tolerance, at least "
          f"{calibrate.FLOOR:g}; " + (f"bands below it: {', '.join(short)}" if short else "every band is at or above it"))
    return 1 if short else 0


def _batch(args, a) -> int:
    from . import batch
    out = Path(args.results_dir) if args.results_dir else Path(args.batch).resolve().parent / "results"

    def show(row):
        print(f"  {row['submission']:<24} {row['score']:7.2f} / {row['max_score']:<6g} {row['latency_s']:6.2f} s",
              flush=True)
    try:
        summary = batch.grade_batch(a.name, args.batch, args.jobs, out, _sources(args, a), timeout_s=args.timeout,
                                    progress=show)
    except ValueError as e:
        return _err("glfx grade --batch", e)
    lat = sorted(r["latency_s"] for r in summary["submissions"] if r["latency_s"] is not None)
    if lat:
        print(f"{len(lat)} submissions in {summary['wall_s']:.1f} s with {args.jobs} job(s); latency per "
              f"submission: median {lat[len(lat) // 2]:.2f} s, max {lat[-1]:.2f} s; test processes that died: "
              f"{summary['children_died']}; grading workers that died: {summary['workers_died']}. Results in {out}")
    return 0


def _grade_one(args, a) -> int:
    from . import gradescope, grader as gr
    if args.results:
        gradescope.write(args.results, gradescope.failure("grading did not finish (time or memory limit of the "
                                                          "grading machine)", a.name))
    def visible_done(partial):              # written before any test not visible runs
        if args.results:
            gradescope.write(args.results, gradescope.results(partial))
    try:
        rep = gr.Grader(a, _sources(args, a), timeout_s=args.timeout, detail=True).grade(args.submission,
                                                                                        on_visible=visible_done)
        data, code = gradescope.results(rep), 0
        print(f"graded in {rep.execution_time:.1f} s; test processes that died: {rep.children_died}; peak memory: "
              f"grader {rep.parent_peak_mb:.0f} MB, largest test {rep.child_peak_mb:.0f} MB", file=sys.stderr)
    except Exception as e:  # noqa: BLE001 - results.json must be written whatever happened
        data, code = gradescope.failure(f"{type(e).__name__}: {e}", a.name), 1
    if args.results:
        gradescope.write(args.results, data)
        print(f"{gradescope.total_score(data):g} points -> {args.results}")
    else:
        import json
        print(json.dumps(data, indent=1))
    return code


def grade_main(argv) -> int:
    """``glfx grade ...``: see the module docstring."""
    args = _grade_parser().parse_args(argv)
    if args.list:
        return _list()
    if args.package:
        return _package(args)
    if args.calibrate:
        return _calibrate(args)
    name = args.assignment
    bundle = args.bundle or os.environ.get(BUNDLE_ENV)
    if not name and bundle and (Path(bundle) / "assignment.txt").is_file():
        name = (Path(bundle) / "assignment.txt").read_text().strip()
    if not name:
        return _err("glfx grade", "--assignment NAME is required (glfx grade --list shows them)")
    try:
        a = registry.get(name)
    except ValueError as e:
        return _err("glfx grade", e)
    if args.batch:
        return _batch(args, a)
    if not args.submission:
        return _err("glfx grade", "give SUBMISSION_DIR, --batch DIR, --package NAME or --list")
    return _grade_one(args, a)


# ----------------------------------------------------------------------------- assignment

def export(name, folder, *, force=False, expected=True) -> list:
    """Write the student folder of assignment ``name``: scaffold, README, public tests and
    (unless ``expected=False``) the public tests' expected results. Returns the paths written.
    An existing student file is kept unless ``force``."""
    from . import grader as gr, references
    from .sandbox import Sandbox
    a = registry.get(name)
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for src in (a.scaffold, a.folder / "README.md", a.public_tests):
        dst = folder / src.name
        if dst.exists() and src == a.scaffold and not force:
            print(f"keeping your {dst} (use --force to replace it by the scaffold)")
            continue
        shutil.copy(src, dst)
        written.append(dst)
    if expected:
        src = gr.sources(a, student_dir=folder, include_hidden=False)
        if references.STUDENT_EDITION:              # no reference chunks here: the edition ships them
            shipped = references.shipped_root() / a.name
            src.data.mkdir(parents=True, exist_ok=True)
            for case in src.cases():
                f = references.path_for(shipped, case)
                if not f.is_file():
                    raise FileNotFoundError(f"this student edition lacks the expected results of {case.name!r} "
                                            f"({f}); ask the lecturer for an edition built from the same tests")
                shutil.copy(f, references.path_for(src.data, case))
                written.append(references.path_for(src.data, case))
        else:
            written += references.build(a, src.cases(), src.data, Sandbox())
    return written


def assignment_main(argv) -> int:
    """``glfx assignment list | export NAME DIR | use DIR | edition OUT [--from DIR]``."""
    ap = argparse.ArgumentParser(prog="glfx assignment", description="Assignment scaffolds for students and "
                                 "lecturers.")
    sub = ap.add_subparsers(dest="action", metavar="ACTION", required=True)
    sub.add_parser("list", help="list the assignments")
    p = sub.add_parser("export", help="write the student folder: scaffold, README, public tests and their "
                       "expected results")
    p.add_argument("name", metavar="NAME")
    p.add_argument("folder", metavar="DIR")
    p.add_argument("--force", action="store_true", help="replace an existing student file by the scaffold")
    p.add_argument("--no-expected", action="store_true", help="skip computing the expected results")
    p = sub.add_parser("use", help="check a folder of student files and show how to render the lessons with them")
    p.add_argument("folder", metavar="DIR")
    p = sub.add_parser("edition", help="write a copy of glfx whose assigned chunks are the scaffolds (or "
                       "--from a folder of student files), to pip install")
    p.add_argument("out", metavar="OUT")
    p.add_argument("--from", dest="source", metavar="DIR", help="student files to use instead of the scaffolds")
    args = ap.parse_args(argv)
    from . import edition
    try:
        if args.action == "list":
            return _list()
        if args.action == "export":
            for p in export(args.name, args.folder, force=args.force, expected=not args.no_expected):
                print(p)
            return 0
        if args.action == "use":
            chunks = edition.use(args.folder)
            print("These chunks will be the student's files:\n  " + "\n  ".join(chunks))
            print(f"Render the lessons with them:\n  export {edition.ENV}={Path(args.folder).resolve()}")
            return 0
        out = edition.build(args.out, args.source)
        print(f"student edition in {out}; install it with: pip install {out}")
        return 0
    except (ValueError, FileNotFoundError, FileExistsError) as e:
        return _err(f"glfx assignment {args.action}", e)


def main(argv=None) -> int:
    """``python -m glfx.grading.cli check|grade|assignment ...``."""
    argv = list(sys.argv[1:] if argv is None else argv)
    mains = {"check": check_main, "grade": grade_main, "assignment": assignment_main}
    if not argv or argv[0] not in mains:
        print(__doc__)
        return 2
    return mains[argv[0]](argv[1:])


if __name__ == "__main__":
    sys.exit(main())
