"""Python tools of the RotorAuxBearing FMU (installed editable into .venv by scripts/setup.sh).

Modules:
    paths        the repository root, the built FMUs and the out/ tree of generated files
    nominal      the docs/model.md default parameters the checks compare against
    fmi          typed get/set by variable type, model start values, CSV and input tables
    fmpy_log     one process-wide FMI logger behind fmpy's printf proxy, and simulate()
    slave        Slave: a hand-driven fmpy FMU2Slave with name-based access
    plotting     matplotlib with the non-interactive backend
    demo         the default experiment through fmpy (out/default-run.csv, .png)
    bench        the cost of one co-simulation step through fmpy
    closed_loop  RotorAuxBearing + AmbController: Python master, FMU container, SSP, study
"""
