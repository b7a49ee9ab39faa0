"""The layout of the simulator kernels' arrays: the indices of the float and int parameter
vectors (fp, ip), the integrator state (fst), the counters (cnt), the sphere table (sph), the
impact-log columns, the return codes, and the size tag (see the package docstring).
"""

# ---- float parameter vector fp ----
FP_KT, FP_CT, FP_M0, FP_OMEGA0, FP_G, FP_E, FP_MU = 0, 1, 2, 3, 4, 5, 6
FP_WS00, FP_WS01, FP_WS11 = 7, 8, 9
FP_XDROP, FP_YREL, FP_HC, FP_DTDROP, FP_TR0, FP_THSTAR = 10, 11, 12, 13, 14, 15
FP_L1, FP_L, FP_RTOL, FP_ATOL, FP_HMAX, FP_TPROJ, FP_MSPH, FP_YDEAD = 16, 17, 18, 19, 20, 21, 22, 23
N_FP = 24
# ---- int parameter vector ip ----
IP_SCHED, IP_REIMP, IP_STOPIMP, IP_MAXIMP = 0, 1, 2, 3
N_IP = 4
# ---- float integrator state fst ----
FS_T, FS_H, FS_TPROJ = 0, 1, 2
N_FS = 3
# ---- counters cnt ----
CNT_NEXTK, CNT_NIMP, CNT_NSAMP, CNT_NFEV = 0, 1, 2, 3
CNT_NSTEP, CNT_NREJ, CNT_ISAMP, CNT_NSKIP = 4, 5, 6, 7
N_CNT = 8
# ---- sphere table sph (MAXS rows) ----
SP_T0, SP_X0, SP_Y0, SP_VX, SP_VY, SP_STATUS, SP_ID, SP_NIMP = 0, 1, 2, 3, 4, 5, 6, 7
N_SP = 8
MAXS = 8
# ---- impact log columns ----
L_T, L_LINK, L_D, L_UM, L_UP, L_P, L_FT, L_ELOST, L_DTM, L_SID = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
L_TH1, L_XC, L_YC, L_WTOT, L_WS, L_GQD, L_UTM, L_UTP = 10, 11, 12, 13, 14, 15, 16, 17
N_LOG = 18
LOG_NAMES = ("t_s", "link", "d_m", "u_minus_m_s", "u_plus_m_s", "impulse_N_s",
             "friction_impulse_N_s", "energy_lost_J", "dT_mech_J", "sphere", "theta1_rad",
             "x_contact_m", "y_contact_m", "w_total_1_kg", "w_sphere_1_kg",
             "Gqdot_plus_m_s", "ut_minus_m_s", "ut_plus_m_s")
# ---- return status ----
ST_DONE, ST_IMPACT, ST_LOGFULL, ST_NOSLOT, ST_HMIN = 0, 1, 2, 3, 4


def size_tag(N: int) -> tuple:
    """The ``nt`` argument of the kernels for N coordinates (see the module docstring)."""
    return (0,) * int(N)
