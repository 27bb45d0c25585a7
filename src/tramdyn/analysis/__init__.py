"""tramdyn.analysis: reproduction of the paper (runs, summary, figures) and run reports.

:mod:`tramdyn.analysis.reproduce` holds the run list, the skip-if-unchanged runner and the
summary of the paper's numbers; :mod:`tramdyn.analysis.figures` draws the paper-like figures;
:mod:`tramdyn.analysis.report` makes a run's per-segment table and report page
(``tramdyn report``), drawn by :mod:`tramdyn.analysis.report_figures`.
"""
