"""The replication report: paper/replication.md + results -> paper/replication.html and paper/replication.pdf.

Every number in the article is a placeholder resolved from the pipeline's
outputs by :mod:`qcar.repro.report`; an unresolved one stops the stage with the key
and line named.  The HTML is self-contained (figures embedded); the PDF is
the same template typeset as an article by the ``typst`` wheel
(:mod:`qcar.repro.report.article`: the wheel's own fonts, no date), so it
needs nothing from the machine.  Both are byte-deterministic DVC outputs.
"""

from __future__ import annotations

import time

from qcar.repro import paths, report


def main() -> None:
    for build in (report.build, report.build_pdf):
        t0 = time.perf_counter()
        out = build()
        print(f"wrote {out.relative_to(paths.ROOT)} ({out.stat().st_size / 1e6:.2f} MB) in {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
