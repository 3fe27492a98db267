"""Input and output: batch files, JSON records, tables, YAML and atomic writes.

* :mod:`~dustmap.io.yamlfile` -- the one YAML/number reader (a leaf: no dustmap imports).
* :mod:`~dustmap.io.atomic` -- output files that are complete or absent (a leaf).
* :mod:`~dustmap.io.batch` -- chunked batch readers for CSV and .npz.
* :mod:`~dustmap.io.writers` -- batch writers (CSV, JSON, JSON lines, .npz).
* :mod:`~dustmap.io.records` -- JSON records of classifications and outcomes.
* :mod:`~dustmap.io.tables` -- the rich tables of the command line.

This package's ``__init__`` imports nothing, so the model can use the leaf
modules without loading the batch machinery.
"""
