"""Calibration, one home: PyBullet rigs render (``rigs``), the sensing model is fitted (``fit``)."""
