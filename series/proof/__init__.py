"""The certified avalanche: the stages of :mod:`slump.series.model` again in ball arithmetic
(python-flint), so that every digit is proven — the modal sums with proven tails
(:mod:`.sums`), the onset (:mod:`.onset`), the arrest (:mod:`.arrest`) and the whole
(:mod:`.avalanche`)."""
