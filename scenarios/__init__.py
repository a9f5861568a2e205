"""Bundled scenario files (TOML) and example rule files; data only, no code."""
