"""Vector output ports that copy fields of one cache entry.

The ZMP systems compute all their outputs in one pass (over the contacts, or
over the feet) into a small object of named arrays; each port copies one of
them, so no output slices a packed vector and the pass runs once per context
change whatever the number of ports evaluated.
"""

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer


def DeclareCachedVectorOutputs(
    system, cache_name, allocate, calc, ports, prerequisites=None
):
    """Declares on ``system`` the cache entry ``cache_name``, which depends on
    ``prerequisites`` (tickets; by default all its inputs), holds
    ``allocate()`` and is filled by ``calc(context, value)``, and one vector
    output port per ``(name, size, field)`` in ``ports`` that copies
    ``field(value)``. Returns the ports, in order."""
    if prerequisites is None:
        prerequisites = {system.all_input_ports_ticket()}
    cache = system.DeclareCacheEntry(
        cache_name,
        ValueProducer(allocate=lambda: AbstractValue.Make(allocate()), calc=calc),
        prerequisites,
    )
    prerequisites = {cache.ticket()}

    def declare(name, size, field):
        return system.DeclareVectorOutputPort(
            name,
            size,
            lambda context, out: out.SetFromVector(field(cache.Eval(context))),
            prerequisites_of_calc=prerequisites,
        )

    return [declare(name, size, field) for name, size, field in ports]
