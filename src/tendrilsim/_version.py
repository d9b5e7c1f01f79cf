"""The package version, in a module of the bottom floor (files written by any floor name it)."""

__version__ = "0.1.0"
