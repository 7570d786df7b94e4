"""The command lines of the Python tools, one module per tool; ``python -m nearfar TOOL`` (and the
C++ CLI's ``nearfar compare`` / ``nearfar bench``) dispatch to them. Each module has
``add_arguments(parser)``, ``run(args) -> exit code`` and ``main(argv)``. They sit above the
libraries they drive (compare, report, bench), which never import them."""
