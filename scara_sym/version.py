"""scara-sym's version string (pyproject.toml's), in a module of its own so that any module can
read it without importing the package's __init__ (that edge would close an import cycle)."""

VERSION = "0.1.0"
