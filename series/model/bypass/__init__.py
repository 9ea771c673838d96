"""The bypass stage, paper §3.2: the modal sums (:mod:`.sums`) and what evaluates them
(:mod:`.modal`, :mod:`.transform` at short times), the onset t_d* (:mod:`.onset`), the shape
factors (:mod:`.shape`), the paper's shortcuts (:mod:`.paper`) and the stage (:mod:`.stage`)."""
