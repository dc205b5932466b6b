#!/usr/bin/python3
"""r3dverif.cost_table on made-up records: a run's CPU time is on every one of its records and
must be counted once; per case the run count, the CPU sum and the dearest run; then the total."""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import r3dverif  # noqa: E402


def rec(case, run, q, cpu):
    return {"case": case, "run": run, "quantity": q, "cpu_s": cpu}


records = [rec("a", "coarse", "Lf", 1.2), rec("a", "coarse", "Df", 1.2),
           rec("a", "fine", "Lf", 10.4), rec("a", "fine", "Df", 10.4), rec("a", "fine", "W", 10.4),
           rec("b", "only", "p", 0.7)]
rows = r3dverif.cost_table(records)
expected = ["| a | 2 | 11.6 | fine | 10.4 |", "| b | 1 | 0.7 | only | 0.7 |",
            "| all | 3 | 12.3 | | |"]
missing = [e for e in expected if e not in rows]
print("\n".join(rows))
if missing:
    sys.exit(f"test_cost_table: rows missing: {missing}")
print("test_cost_table: ok")
