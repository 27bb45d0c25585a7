"""The envelope's pass table on hand-made rows: grouping over seeds, counts and worst times."""

from __future__ import annotations

import math

from tramdyn.sweep.envelope import case_label, envelope_markdown, envelope_table


def _row(radius, seed, status="ok", duration=20.0, **metrics):
    row = {"case_id": f"{radius}-{seed}", "status": status, "error": "", "netcdf": None,
           "metrics": "edcs_timing", "track.curve.radius": radius, "vehicle.load": "tare",
           "track.irregularity.seed": seed, "duration": duration, "speed": 5.0}
    for bogie in ("B1", "B2"):
        row.update({f"edcs_pass_{bogie}": 1.0, f"edcs_strict_pass_{bogie}": 1.0,
                    f"edcs_off_after_entry_{bogie}": 0.5,
                    f"edcs_on_after_exit_{bogie}": 1.7, f"edcs_tangent_events_{bogie}": 0.0})
    row.update(metrics)
    return row


def test_rows_of_one_case_differ_only_by_seed_and_duration():
    assert case_label(_row(50, 1)) == case_label(_row(50, 2, duration=30.0))
    assert case_label(_row(50, 1)) != case_label(_row(100, 1))
    assert "edcs_pass" not in case_label(_row(50, 1))
    assert case_label(_row(50, 1)) == "speed=5.0, track.curve.radius=50, vehicle.load=tare"


def test_table_counts_passes_and_takes_the_worst_seed():
    rows = [
        _row(50, 1, edcs_strict_pass_B1=0.0),
        _row(50, 2, edcs_pass_B2=0.0, edcs_strict_pass_B2=0.0, edcs_off_after_entry_B2=2.4),
        _row(100, 1, edcs_on_after_exit_B1=math.nan, edcs_pass_B1=0.0, edcs_strict_pass_B1=0.0,
             edcs_tangent_events_B1=1.0),
        _row(100, 2, status="failed"),
    ]
    table = {(e["case"].split("radius=")[1].split(",")[0], e["bogie"]): e
             for e in envelope_table(rows)}
    assert table[("50", "B1")]["passed"] == 2 and table[("50", "B1")]["seeds"] == 2
    assert table[("50", "B1")]["strict"] == 1
    assert table[("50", "B2")]["passed"] == 1
    assert table[("50", "B2")]["off_worst"] == 2.4
    assert table[("50", "B1")]["on_worst"] == 1.7
    assert table[("100", "B1")]["seeds"] == 1 and table[("100", "B1")]["failed_runs"] == 1
    assert math.isnan(table[("100", "B1")]["on_worst"])  # a seed without 'on'
    assert table[("100", "B1")]["tangent_events"] == 1.0
    text = envelope_markdown(rows)
    # 4 rows x 2 bogies = 8 runs: case 50 passes 2 (B1) + 1 (B2), case 100 only B2 of seed 1
    assert "4 of 8 case-bogie-seed runs pass (50.0 %); 3 (37.5 %) in the strict" in text
    assert "2/2 [strict 1] (0.50, 1.70)" in text
    assert "0/1 (0.50, –), 1 not run, 1 on tangent" in text
