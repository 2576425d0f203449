"""The built-in seed examples: importing this module registers every family's examples."""

import importlib

# One module per seed topic; a module whose robot family is missing is skipped loudly in tests.
MODULES = ("allsolutions", "brrps", "brrps_stagnation", "linapod", "nspu", "orienting", "redundant", "schoenflies")

for _name in MODULES:
    importlib.import_module(f"parakin.examples.{_name}")
