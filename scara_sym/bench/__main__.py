"""`python -m scara_sym.bench`: the benchmark without the command-line entry point."""
import sys

from .command import main

sys.exit(main())
