"""Stability: the loss-of-load criteria (:mod:`.criteria`), loading conditions
(:mod:`.loading`) and Ikeda's roll damping (:mod:`.ikeda`)."""
from .criteria import TABLE_1_1, CriteriaReport, Criterion, CriterionResult, assess, loss_of_load, tandem_phi_x
from .ikeda import VALIDITY, BilgeKeel, IkedaDamping, IkedaRangeWarning, demo_bilge_keels, ikeda_roll_damping
from .loading import LoadingCondition, loading_condition

__all__ = ["TABLE_1_1", "CriteriaReport", "Criterion", "CriterionResult", "assess", "loss_of_load", "tandem_phi_x",
           "LoadingCondition", "loading_condition", "VALIDITY", "BilgeKeel", "IkedaDamping", "IkedaRangeWarning",
           "demo_bilge_keels", "ikeda_roll_damping"]
