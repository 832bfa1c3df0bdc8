"""Perception (the DRC's section 5.1 and Table I): simulated sensors, views, codecs, fitting."""
