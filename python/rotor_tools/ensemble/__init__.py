"""Ensembles of drops (docs/ensembles.md): the file (spec), the draws, one case, the CSV row
store, the serial and Dask runners (engine), statistics and figures (stats), the CLI
`rotor-ensemble` (cli; also `python -m rotor_tools.ensemble`)."""
