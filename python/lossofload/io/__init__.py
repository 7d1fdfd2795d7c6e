"""Files: BEM results (:mod:`.bem`), hull meshes (:mod:`.mesh`), NetCDF output
(:mod:`.netcdf`) and case files (:mod:`.case`)."""
import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from .bem import read_capytaine, read_nemoh, read_wamit, read_wamit_hst, write_wamit
    from .case import Case, CaseError, load_case, read_case, study_options
    from .mesh import read_gdf_mesh, read_nemoh_mesh, write_gdf_mesh, write_nemoh_mesh
    from .netcdf import to_netcdf

# imported at first use (lossofload._lazy): reading a mesh does not load the BEM readers
__getattr__, __dir__ = _lazy.attach(__name__, {
    **dict.fromkeys(["read_capytaine", "read_nemoh", "read_wamit", "read_wamit_hst", "write_wamit"], ".bem"),
    **dict.fromkeys(["Case", "CaseError", "load_case", "read_case", "study_options"], ".case"),
    **dict.fromkeys(["read_gdf_mesh", "read_nemoh_mesh", "write_gdf_mesh", "write_nemoh_mesh"], ".mesh"),
    "to_netcdf": ".netcdf",
})

__all__ = ["read_gdf_mesh", "read_nemoh_mesh", "write_gdf_mesh", "write_nemoh_mesh", "read_capytaine", "read_nemoh",
           "read_wamit", "read_wamit_hst", "write_wamit", "to_netcdf", "Case", "CaseError", "load_case", "read_case",
           "study_options"]
