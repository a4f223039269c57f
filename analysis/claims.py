"""The claims ledger: paper/claims.yaml + stage results -> results/claims.json, .md, metrics.json.

Every verdict is computed by :mod:`qcar.repro.claims` from the thesis value, the
reproduced value and the claim's tolerance.  With ``--update-readme`` the
README's generated verdict block is rewritten from the new counts (a test
checks that README and results/claims.json agree).  results/metrics.json holds
the verdict counts and a few headline values for ``dvc metrics show``/``diff``.
"""

from __future__ import annotations

import sys

from qcar.repro import claims, metrics, paths, results


def main(argv: list[str]) -> None:
    ledger = claims.build()
    results.write_json(paths.CLAIMS_JSON, ledger)
    results.write_text(paths.CLAIMS_MD, claims.markdown(ledger))
    metrics.write(ledger)
    print(claims.summary_line(ledger["counts"]))
    print(claims.summary_line(ledger["check_counts"], "checks"))
    if "--update-readme" in argv:
        text = paths.README.read_text(encoding="utf-8")
        start, end = text.index(claims.README_START), text.index(claims.README_END) + len(claims.README_END)
        paths.README.write_text(text[:start] + claims.readme_block(ledger) + text[end:], encoding="utf-8")


if __name__ == "__main__":
    main(sys.argv[1:])
