"""The application layer: the Python API (:mod:`.api`), the ``slump`` command (:mod:`.cli`),
root tables on a grid (:mod:`.table`), safe files (:mod:`.files`) and what the commands
write (:mod:`.output`)."""
