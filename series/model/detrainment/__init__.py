"""The detrainment stage, paper §3.3: the arrest system (:mod:`.arrest`) integrated by Taylor
series (:mod:`.taylor`; :mod:`.arb_newton`, Newton's iteration on power series in Arb balls, at
high precision), and the stage (:mod:`.stage`)."""
