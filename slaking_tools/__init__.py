"""The project's Python tools, one package for tests/, bench/, postprocess/ and input-scripts/.

    from slaking_tools import harness     # run a LIGGGHTS binary on a script: harness.run(...)
    from slaking_tools import logs        # thermo blocks and "Loop time" lines of a log
    from slaking_tools import readers     # data files, dump custom / dump local files, vars
    from slaking_tools import mpi         # the environment mpirun needs here
    from slaking_tools.paths import REPO, OUR_BINARY, STOCK_BINARY

Entry scripts put the repository root on sys.path (pytest does it through pytest.ini), so
the package imports from any working directory.
"""
