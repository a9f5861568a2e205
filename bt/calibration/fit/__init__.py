"""Fitting: the sensing model from the rigs' records and from missions' looks."""
