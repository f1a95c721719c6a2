"""Issue 2 targets: `villa validate` on the shipped config < 0.5 s wall, `villa --help` < 0.3 s."""

from __future__ import annotations

from _util import machine, time_command, villa


def main() -> None:
    print(f"machine: {machine()}")
    for label, args, target in (
        ("villa --help", ["--help"], 0.3),
        ("villa validate (shipped config)", ["validate"], 0.5),
    ):
        median, best = time_command(villa() + args)
        verdict = "ok" if median < target else "SLOW"
        print(
            f"{label:<34} median {median * 1000:6.0f} ms  best {best * 1000:6.0f} ms  "
            f"target < {target * 1000:.0f} ms  {verdict}"
        )


if __name__ == "__main__":
    main()
