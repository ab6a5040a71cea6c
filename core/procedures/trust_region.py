"""How scipy's trust-region fits (least_squares, method "trf") solve for their steps
when their Jacobian is sparse (the axes' and the rig's, analytic, scipy.sparse): by
LSMR, to these tolerances.

scipy's default (1e-6 on the residuals' and the normal equations' relative errors)
makes each Gauss-Newton step inexact, and a fit started near its minimum (the axes'
later noise rounds, started from the round before) crawled on to scipy's ftol in 6 to
8 Jacobians (then numerical, of about 20 evaluations each). Solved to 1e-12 those
rounds take 3 or 4 (the twin's rig-and-axes set, seed 7: the axes' four rounds 29
Jacobians and 4.3 s of CPU, then 18 and 3.6 s).
"""

SPARSE_STEP_TOLERANCES = {"atol": 1e-12, "btol": 1e-12}  # least_squares' tr_options
