"""LCM message definitions (``*.lcm``) and the Python that ``lcm-gen`` makes of them.

The generated classes live in :mod:`costeer.comms.lcmtypes.costeer_lcm`; they need only the
standard library to encode and decode (the ``lcm`` bus itself is imported where it is used).
"""
