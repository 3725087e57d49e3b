"""``hardisks show``: what made a file and what it holds (state, scene, merged, report)."""

from __future__ import annotations

from ..scenes import show


def main(args) -> int:
    print(show(args.file))
    return 0


def register(subparsers) -> None:
    s = subparsers.add_parser(
        "show",
        help="summarise any netCDF file the project writes",
        description="Print what made a file (its history and provenance) and its key "
        "contents: state files (packings, crater starts, run outputs), scene files, merged "
        "files and the reports' datasets.",
    )
    s.add_argument("file", metavar="FILE.nc", help="a state, scene, merged or report file")
    s.set_defaults(func=main)
