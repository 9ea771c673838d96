"""Physical units (paper §2.3, §5): the scales (:mod:`.dimensional`), drum scenes in TOML
(:mod:`.scenes`), inclination histories (:mod:`.history`) and the direct reference in units
(:mod:`.reference_units`); their files are read and written by :mod:`slump.series.app.output`."""
