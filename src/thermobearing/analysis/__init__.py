"""Signal processing that knows no bearing: amplitude spectra, envelopes and the squared envelope
spectrum, cepstral prewhitening, discrete/random separation, the fast kurtogram."""
