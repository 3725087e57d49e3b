"""``python -m engine show``: what made a scene file and its key results."""

from __future__ import annotations

from ..scenes import show


def main(args) -> int:
    print(show(args.file))
    return 0


def register(subparsers) -> None:
    s = subparsers.add_parser(
        "show",
        help="summarise a scene file",
        description="Print what made a scene file and its key results.",
    )
    s.add_argument("file", metavar="FILE.nc")
    s.set_defaults(func=main)
