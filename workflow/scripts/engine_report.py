"""Shared by the report scripts (report_*.py): their config section and the engine command."""


def section(config, name):
    """The report's settings: config ``name``, or ``reports: {name: ...}`` when reports is a
    mapping; {} if neither is set."""
    sec = config.get(name)
    if sec is None and isinstance(config.get("reports"), dict):
        sec = config["reports"].get(name)
    return sec or {}


def run(name, args):
    """``python -m engine NAME ARGS`` in this process (output to the log); SystemExit if it
    fails."""
    from engine.cli import main

    print(f"python -m engine {name} " + " ".join(args), flush=True)
    rc = main([name, *args])
    if rc not in (0, None):
        raise SystemExit(f"python -m engine {name} exited with status {rc}")
