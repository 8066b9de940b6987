"""The operations the Flight tab's operators and the CLI share.

Each module holds one operation, ``op(targets, options)``: ``targets`` a list of
:class:`~addon.blender.animation.target.Target` (or ``BoneTarget``), ``options`` the operation's
options value (:mod:`addon.operation_options`, or the small frozen dataclass the module
defines). It returns a result value (:class:`.result.Result`): the figures, and ``problems``,
a list of :class:`~addon.problems.Problem` (a refusal, or the warnings of work done). A
refused operation changes nothing. What the Flight tab shows (``settings.last_*``, the stored
comparison) is stored here, so the UI and the CLI see the same; the CLI reads the figures
from the result. :mod:`.targets` resolves what an operator or a command works on.

The library below raises (``ValueError``, :class:`~addon.problems.Refused`); this layer is
where that becomes a refusal value (:func:`.result.refused`). The operators
(``addon.ui.operators``) report a result's problems one way; the CLI prints its refusal as
its one error line and its warnings on stderr.
"""
