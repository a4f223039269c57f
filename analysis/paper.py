"""The replication report: paper/replication.md + results -> paper/replication.html.

Every number in the article is a placeholder resolved from the pipeline's
outputs by :mod:`qcar.repro.report`; an unresolved one stops the stage with the key
and line named.  The HTML is self-contained (figures embedded) and
byte-deterministic.  A PDF is made as well when an HTML-to-PDF toolchain is on
this machine; otherwise a "PDF skipped: ..." line says why.  The PDF is not a
DVC output, so nothing depends on it.
"""

from __future__ import annotations

import time

from qcar.repro import paths, report


def main() -> None:
    t0 = time.perf_counter()
    out = report.build()
    print(f"wrote {out.relative_to(paths.ROOT)} ({out.stat().st_size / 1e6:.2f} MB) in {time.perf_counter() - t0:.1f} s")
    print(report.build_pdf(out))


if __name__ == "__main__":
    main()
