"""The avalanche of paper §3 through its stages: the regime (:mod:`.regime`), entrainment in
closed form (:mod:`.entrainment`), bypass by the modal series (:mod:`.bypass`), detrainment to
arrest by Taylor series (:mod:`.detrainment`), and the lazy facade over them
(:mod:`.avalanche`)."""
