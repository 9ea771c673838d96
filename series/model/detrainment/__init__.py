"""The detrainment stage, paper §3.3: the arrest system (:mod:`.arrest`) integrated by Taylor
series (:mod:`.taylor`, :mod:`.taylor_newton` at high precision), and the stage
(:mod:`.stage`)."""
