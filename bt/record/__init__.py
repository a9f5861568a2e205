"""Run recording and viewing: the trace, the viewer's recording and page, plots."""
