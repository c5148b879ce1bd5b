"""The ``neurogel`` command-line program: thin commands over the library."""
