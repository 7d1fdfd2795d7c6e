"""Radiation forces in the time domain: BEM data, retardation functions and their
state-space fit.

Cummins' equation (eq. 2.76) with the memory force

    mu(t) = int_0^t K(tau) v(t - tau) dtau,   K(t) = (2/pi) int_0^inf B(w) cos(w t) dw  (2.78)

(B_inf = 0: zero speed, potential flow), entering the equations of motion as -mu, in
body axes about the data's reference point (docs/conventions.md).

This package

1. holds the frequency-domain data (`HydroData`, :mod:`.hydrodata`; the BEM file
   readers are in :mod:`lossofload.io.bem`);
2. computes K(t) from B(omega) (`retardation_functions`, :mod:`.retardation`, with the
   spectrum used for it);
3. checks A_inf against Ogilvie's relation (`check_ogilvie`) and estimates it when the
   data lack it (`estimate_added_mass_inf`), also in :mod:`.retardation`;
4. fits every element K_ij(t) by Prony's method (eqs. 2.89-2.92, :mod:`.prony`), flips
   unstable poles (2.93-2.94), enforces passivity of the coupled system (2.96-2.113 and
   the iterative policy of Section 2.5.4, :mod:`.passivity`) and proves it by the exact
   test of :mod:`.certificate` (`fit_radiation`, :mod:`.fit`), returning a
   `RadiationModel` (:mod:`.model`, with the state-space layout handed to the Rust
   core; `RadiationModel.passivity` gives its `PassivityCertificate`);
5. offers the direct convolution of K(t) as a force model (`ConvolutionRadiation`,
   :mod:`.convolution`).
"""
import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from .certificate import PassivityBand, PassivityCertificate
    from .convolution import ConvolutionRadiation
    from .fit import fit_radiation
    from .hydrodata import DOF_NAMES, SYMMETRY_RTOL, HydroData, HydroDataWarning
    from .model import ElementFit, RadiationModel, write_hydrodyn_ss
    from .passivity import PassivityError, enforce_passivity
    from .prony import flip_unstable, prony, prony_step
    from .realisation import real_state_space
    from .retardation import (
        DampingSpectrum,
        OgilvieCheck,
        RadiationWarning,
        RetardationFunctions,
        check_ogilvie,
        damping_spectrum,
        estimate_added_mass_inf,
        ogilvie_added_mass_inf,
        retardation_functions,
    )

# imported at first use (lossofload._lazy): loading a shipped RadiationModel does not load the fitting code
__getattr__, __dir__ = _lazy.attach(__name__, {
    "ConvolutionRadiation": ".convolution", "fit_radiation": ".fit",
    **dict.fromkeys(["PassivityBand", "PassivityCertificate"], ".certificate"),
    **dict.fromkeys(["DOF_NAMES", "SYMMETRY_RTOL", "HydroData", "HydroDataWarning"], ".hydrodata"),
    **dict.fromkeys(["ElementFit", "RadiationModel", "write_hydrodyn_ss"], ".model"),
    "real_state_space": ".realisation",
    **dict.fromkeys(["PassivityError", "enforce_passivity"], ".passivity"),
    **dict.fromkeys(["flip_unstable", "prony", "prony_step"], ".prony"),
    **dict.fromkeys(["DampingSpectrum", "OgilvieCheck", "RadiationWarning", "RetardationFunctions", "check_ogilvie",
                     "damping_spectrum", "estimate_added_mass_inf", "ogilvie_added_mass_inf",
                     "retardation_functions"], ".retardation"),
}, shadowed=("prony",))  # radiation.prony is the function, as when it was imported here

__all__ = [
    "DOF_NAMES", "SYMMETRY_RTOL", "HydroData", "HydroDataWarning",
    "DampingSpectrum", "OgilvieCheck", "RadiationWarning", "RetardationFunctions", "check_ogilvie",
    "damping_spectrum", "estimate_added_mass_inf", "ogilvie_added_mass_inf", "retardation_functions",
    "flip_unstable", "prony", "prony_step",
    "ElementFit", "RadiationModel", "real_state_space", "write_hydrodyn_ss",
    "PassivityError", "enforce_passivity", "PassivityBand", "PassivityCertificate",
    "fit_radiation",
    "ConvolutionRadiation",
]
