"""The ``satfmu`` command line: build, validate and describe the FMUs.

    satfmu build [MODEL ...]          build FMUs from fmu_src/ into models/ (source checkout)
    satfmu validate FMU [FMU ...]     fmpy validate + fmutool -check; exit 1 on any problem
    satfmu info FMU [--markdown]      print the FMU's interface
"""
import argparse
import importlib.util
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _build(args):
    script = REPO / "build_scripts" / "build_fmus.py"
    if not script.exists():
        sys.exit(f"satfmu build: expected a source checkout with {script}, found none "
                 "(the FMU sources are not part of the installed package)")
    spec = importlib.util.spec_from_file_location("build_fmus", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.main(args.models + (["--out", args.out] if args.out else []))


def _validate(args):
    from .fmi.conformance import validate
    bad = 0
    for path in args.fmus:
        problems = validate(path)
        print(f"{path}: {'no problems' if not problems else f'{len(problems)} problem(s)'}")
        for p in problems:
            print(f"  - {p}")
        bad += bool(problems)
    return 1 if bad else 0


def _info(args):
    from .fmi.interface import markdown_table, text_table
    print(markdown_table(args.fmu) if args.markdown else text_table(args.fmu))
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(prog="satfmu", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("build", help="build FMUs from fmu_src/ into models/")
    p.add_argument("models", nargs="*")
    p.add_argument("--out", help="output folder (default models/)")
    p.set_defaults(func=_build)
    p = sub.add_parser("validate", help="check FMUs with fmpy and fmutool")
    p.add_argument("fmus", nargs="+")
    p.set_defaults(func=_validate)
    p = sub.add_parser("info", help="print an FMU's interface")
    p.add_argument("fmu")
    p.add_argument("--markdown", action="store_true", help="as a Markdown table")
    p.set_defaults(func=_info)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
