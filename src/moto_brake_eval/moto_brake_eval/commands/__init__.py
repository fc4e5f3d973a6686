"""Sub-commands of `moto-brake`: each module has register(subparsers)."""
