"""The avalanche from failure to arrest: entrainment, bypass series and detrainment."""
