"""The ``scoopcell`` command line: one module per verb, each registering its own sub-command."""
