"""Incident waves: regular and long-crested irregular seas, their spectra and the
dispersion relation. Pure NumPy; the phase convention, the wave frame and the ramp are
stated in docs/conventions.md, "Waves and excitation".

- :class:`RegularWave` ``(amplitude, omega, heading=0.0, phase=0.0, ramp=None)``;
- :class:`IrregularWave` ``(spectrum, heading=0.0, seed=0, n_components=200, ramp=None)``;
- spectra :class:`Jonswap` ``(hs, tp, gamma=3.3)``, :class:`PiersonMoskowitz` ``(hs, tp)``,
  :class:`TabulatedSpectrum` ``(omega, density)``;
- :func:`wave_number` (deep or finite depth), :func:`ramp_factor`;
- :class:`WaveWarning`: a wave's energy where the hydrodynamic data end.
"""
from .dispersion import wave_number
from .spectra import ENERGY_OUTSIDE_THRESHOLD, Jonswap, PiersonMoskowitz, Spectrum, TabulatedSpectrum, WaveWarning
from .wave import DEFAULT_COMPONENTS, RAMP_PERIODS, TAIL_ENERGY, IrregularWave, RegularWave, ramp_factor

__all__ = ["RegularWave", "IrregularWave", "Spectrum", "Jonswap", "PiersonMoskowitz", "TabulatedSpectrum",
           "WaveWarning", "wave_number", "ramp_factor", "ENERGY_OUTSIDE_THRESHOLD", "DEFAULT_COMPONENTS",
           "RAMP_PERIODS", "TAIL_ENERGY"]
