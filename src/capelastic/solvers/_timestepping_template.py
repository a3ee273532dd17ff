# Numba template for the slender dynamics (appended to the generated "slender-dynamics" module).
#
# Calls the sympy-generated kernels of capelastic.solvers.timestepping._build_dynamics:
#   pic(hL, hC, hR, dz, par) -> (Pi, dPi/dhL, dPi/dhC, dPi/dhR)   cell pressure, interior stencil
#   pir(hL, hC, hB, dz, par) -> (Pi, dPi/dhL, dPi/dhC)             last cell before h = hB wall
#   surf(hm, g, par), Eh(h, par)                                   energy densities
# Layout of the state y: y[0:N] = A = h^2 at cell centres, y[N:N+nv] = v at faces.
# bc = 0: periodic (nv = N, face j between cells j-1 and j, indices mod N);
# bc = 1: "paper" (nv = N + 1, faces 0..N, v_0 = v_N = 0, symmetry at z = 0, h = hB at z = L).
# Self-contained: only math / numpy / numba (nb, np, math imported by the module header).

@nb.njit(cache=True)
def ce_pressure(h, N, bc, dz, hB, par, P, dPm, dPc, dPp):
    # dP* are derivatives with respect to h of the neighbours (im, i, ip); for bc = 1 the left
    # ghost is h_{-1} = h_0 (symmetry), so its derivative is added to the centre.
    for i in range(N):
        if bc == 0:
            im = i - 1 if i > 0 else N - 1
            ip = i + 1 if i < N - 1 else 0
            r = pic(h[im], h[i], h[ip], dz, par)
            P[i] = r[0]
            dPm[i] = r[1]
            dPc[i] = r[2]
            dPp[i] = r[3]
        elif i == 0:
            r = pic(h[0], h[0], h[1], dz, par)
            P[i] = r[0]
            dPm[i] = 0.0
            dPc[i] = r[1] + r[2]
            dPp[i] = r[3]
        elif i == N - 1:
            r3 = pir(h[N - 2], h[N - 1], hB, dz, par)
            P[i] = r3[0]
            dPm[i] = r3[1]
            dPc[i] = r3[2]
            dPp[i] = 0.0
        else:
            r = pic(h[i - 1], h[i], h[i + 1], dz, par)
            P[i] = r[0]
            dPm[i] = r[1]
            dPc[i] = r[2]
            dPp[i] = r[3]


@nb.njit(cache=True)
def ce_pressure0(h, N, bc, dz, hB, par, P):
    # pressures only (the residual needs no derivatives)
    for i in range(N):
        if bc == 0:
            im = i - 1 if i > 0 else N - 1
            ip = i + 1 if i < N - 1 else 0
            P[i] = pic0(h[im], h[i], h[ip], dz, par)
        elif i == 0:
            P[i] = pic0(h[0], h[0], h[1], dz, par)
        elif i == N - 1:
            P[i] = pir0(h[N - 2], h[N - 1], hB, dz, par)
        else:
            P[i] = pic0(h[i - 1], h[i], h[i + 1], dz, par)


@nb.njit(cache=True)
def ce_rhs(y, N, nv, bc, dz, Oh, hB, par, f, P, dPm, dPc, dPp, h):
    """f = dy/dt of the semi-discrete equations; False if some A <= 0 or a value is not finite."""
    for i in range(N):
        if not (y[i] > 0.0):
            return False
        h[i] = math.sqrt(y[i])
    ce_pressure0(h, N, bc, dz, hB, par, P)
    # mass: dA_i/dt = -(F_{i+1} - F_i)/dz, F_j = A_f v_j with A_f the mean of the two cells
    for i in range(N):
        if bc == 0:
            jr = i + 1 if i < N - 1 else 0
            il = i - 1 if i > 0 else N - 1
            Fl = 0.5 * (y[il] + y[i]) * y[N + i]
            Fr = 0.5 * (y[i] + y[jr]) * y[N + jr]
        else:
            Fl = 0.0 if i == 0 else 0.5 * (y[i - 1] + y[i]) * y[N + i]
            Fr = 0.0 if i == N - 1 else 0.5 * (y[i] + y[i + 1]) * y[N + i + 1]
        f[i] = -(Fr - Fl) / dz
    c = 3.0 * Oh / (dz * dz)
    for j in range(nv):
        if bc == 1 and (j == 0 or j == N):
            f[N + j] = 0.0
            continue
        if bc == 0:
            l = j - 1 if j > 0 else N - 1
            r = j
            jm = j - 1 if j > 0 else N - 1
            jp = j + 1 if j < N - 1 else 0
        else:
            l = j - 1
            r = j
            jm = j - 1
            jp = j + 1
        Al = y[l]
        Ar = y[r]
        Af = 0.5 * (Al + Ar)
        vm = y[N + jm]
        v0 = y[N + j]
        vp = y[N + jp]
        # advection as the gradient of the kinetic head k_i = (v_i^2 + v_{i+1}^2)/4: with it the
        # semi-discrete kinetic + free energy decays exactly by the viscous dissipation
        adv = (vp * vp - vm * vm) / (4.0 * dz)
        visc = c * (Ar * (vp - v0) - Al * (v0 - vm)) / Af
        f[N + j] = -(P[r] - P[l]) / dz - adv + visc
    for k in range(N + nv):
        if not math.isfinite(f[k]):
            return False
    return True


@nb.njit(cache=True)
def ce_jac(y, N, nv, bc, dz, Oh, hB, par, rows, cols, vals, P, dPm, dPc, dPp, h):
    """Jacobian df/dy in COO form (duplicates are summed); returns nnz (-1 if invalid state)."""
    for i in range(N):
        if not (y[i] > 0.0):
            return -1
        h[i] = math.sqrt(y[i])
    ce_pressure(h, N, bc, dz, hB, par, P, dPm, dPc, dPp)
    return ce_jac_p(y, N, nv, bc, dz, Oh, rows, cols, vals, dPm, dPc, dPp, h)


@nb.njit(cache=True)
def ce_jac_p(y, N, nv, bc, dz, Oh, rows, cols, vals, dPm, dPc, dPp, h):
    # the Jacobian given h and the pressure derivatives of the same state (as left by ce_rhs)
    k = 0
    for i in range(N):
        if bc == 0:
            il = i - 1 if i > 0 else N - 1
            ir = i + 1 if i < N - 1 else 0
            jl = i
            jr = ir
            has_l = True
            has_r = True
        else:
            il = i - 1
            ir = i + 1
            jl = i
            jr = i + 1
            has_l = i > 0
            has_r = i < N - 1
        if has_r:
            Afr = 0.5 * (y[i] + y[ir])
            vr = y[N + jr]
            rows[k] = i; cols[k] = N + jr; vals[k] = -Afr / dz; k += 1
            rows[k] = i; cols[k] = ir; vals[k] = -0.5 * vr / dz; k += 1
            rows[k] = i; cols[k] = i; vals[k] = -0.5 * vr / dz; k += 1
        if has_l:
            Afl = 0.5 * (y[il] + y[i])
            vl = y[N + jl]
            rows[k] = i; cols[k] = N + jl; vals[k] = Afl / dz; k += 1
            rows[k] = i; cols[k] = il; vals[k] = 0.5 * vl / dz; k += 1
            rows[k] = i; cols[k] = i; vals[k] = 0.5 * vl / dz; k += 1
    c = 3.0 * Oh / (dz * dz)
    for j in range(nv):
        if bc == 1 and (j == 0 or j == N):
            continue
        if bc == 0:
            l = j - 1 if j > 0 else N - 1
            r = j
            jm = j - 1 if j > 0 else N - 1
            jp = j + 1 if j < N - 1 else 0
            lm = l - 1 if l > 0 else N - 1
            rp = r + 1 if r < N - 1 else 0
        else:
            l = j - 1
            r = j
            jm = j - 1
            jp = j + 1
            lm = l - 1 if l > 0 else 0
            rp = r + 1 if r < N - 1 else N - 1
        row = N + j
        # pressure gradient -(P_r - P_l)/dz; dP/dA = dP/dh / (2h)
        if not (bc == 1 and r == N - 1):
            rows[k] = row; cols[k] = rp; vals[k] = -dPp[r] / (2.0 * h[rp]) / dz; k += 1
        rows[k] = row; cols[k] = r; vals[k] = -dPc[r] / (2.0 * h[r]) / dz; k += 1
        rows[k] = row; cols[k] = l; vals[k] = -dPm[r] / (2.0 * h[l]) / dz; k += 1
        rows[k] = row; cols[k] = r; vals[k] = dPp[l] / (2.0 * h[r]) / dz; k += 1
        rows[k] = row; cols[k] = l; vals[k] = dPc[l] / (2.0 * h[l]) / dz; k += 1
        if not (bc == 1 and l == 0):
            rows[k] = row; cols[k] = lm; vals[k] = dPm[l] / (2.0 * h[lm]) / dz; k += 1
        Al = y[l]
        Ar = y[r]
        Af = 0.5 * (Al + Ar)
        vm = y[N + jm]
        v0 = y[N + j]
        vp = y[N + jp]
        rows[k] = row; cols[k] = N + jp; vals[k] = -vp / (2.0 * dz) + c * Ar / Af; k += 1
        rows[k] = row; cols[k] = N + jm; vals[k] = vm / (2.0 * dz) + c * Al / Af; k += 1
        rows[k] = row; cols[k] = N + j; vals[k] = -2.0 * c; k += 1
        Dr = vp - v0
        Dl = v0 - vm
        Nv = Ar * Dr - Al * Dl
        rows[k] = row; cols[k] = r; vals[k] = c * (Dr / Af - 0.5 * Nv / (Af * Af)); k += 1
        rows[k] = row; cols[k] = l; vals[k] = c * (-Dl / Af - 0.5 * Nv / (Af * Af)); k += 1
    return k


@nb.njit(cache=True)
def ce_diagnostics(y, N, nv, bc, dz, Oh, hB, par, out):
    """out = (volume, free energy, kinetic energy, dissipation rate, max|v|), per pi (units of
    pi h0^3, pi gamma h0^2, pi gamma h0^2 / time)."""
    alpha = par[0]
    vol = 0.0
    el = 0.0
    for i in range(N):
        vol += y[i]
        # E = (w + 3 h^2 / 2) / alpha carries the paper's pressure offset: remove it here
        el += Eh(math.sqrt(y[i]), par) - 1.5 * y[i] / alpha
    vol *= dz
    sf = 0.0
    kin = 0.0
    if bc == 0:
        for j in range(N):
            l = j - 1 if j > 0 else N - 1
            hl = math.sqrt(y[l])
            hr = math.sqrt(y[j])
            sf += surf(0.5 * (hl + hr), (hr - hl) / dz, par)
            kin += 0.25 * (y[l] + y[j]) * y[N + j] * y[N + j]
    else:
        for j in range(1, N):
            hl = math.sqrt(y[j - 1])
            hr = math.sqrt(y[j])
            sf += surf(0.5 * (hl + hr), (hr - hl) / dz, par)
            kin += 0.25 * (y[j - 1] + y[j]) * y[N + j] * y[N + j]
        h0 = math.sqrt(y[0])
        hn = math.sqrt(y[N - 1])
        sf += 0.5 * surf(h0, 0.0, par)
        sf += 0.5 * surf(0.5 * (hn + hB), 2.0 * (hB - hn) / dz, par)
    diss = 0.0
    vmax = 0.0
    for i in range(N):
        jr = i + 1
        if bc == 0 and jr == N:
            jr = 0
        d = y[N + jr] - y[N + i]
        diss += y[i] * d * d
    for j in range(nv):
        a = abs(y[N + j])
        if a > vmax:
            vmax = a
    out[0] = vol
    out[1] = (sf + el) * dz
    out[2] = kin * dz
    out[3] = 3.0 * Oh * diss / dz
    out[4] = vmax


# ------------------------------------------------------------------ banded LU (no pivoting)
@nb.njit(cache=True)
def ce_band_assemble(rows, cols, vals, nnz, pos, kl, ku, scale, diag, ab):
    """ab (transposed band layout ab[j, ku + i - j]: columns contiguous) = diag I + scale J, permuted."""
    n = ab.shape[0]
    for b in range(n):
        for a in range(ab.shape[1]):
            ab[b, a] = 0.0
    for b in range(n):
        ab[b, ku] = diag
    for k in range(nnz):
        i = pos[rows[k]]
        j = pos[cols[k]]
        ab[j, ku + i - j] += scale * vals[k]


@nb.njit(cache=True)
def ce_band_lu(ab, kl, ku):
    # Gaussian elimination without pivoting: the BDF matrix a0/dt I - J is dominated by its
    # diagonal blocks (viscous, 1/dt); a tiny pivot returns False and the step is retried smaller.
    n = ab.shape[0]
    for kk in range(n):
        piv = ab[kk, ku]
        if not (abs(piv) > 1e-300) or not math.isfinite(piv):
            return False
        imax = min(n - 1, kk + kl)
        jmax = min(n - 1, kk + ku)
        for i in range(kk + 1, imax + 1):
            lik = ab[kk, ku + i - kk] / piv
            ab[kk, ku + i - kk] = lik
            if lik != 0.0:
                for jj in range(kk + 1, jmax + 1):
                    ab[jj, ku + i - jj] -= lik * ab[jj, ku + kk - jj]
    return True


@nb.njit(cache=True)
def ce_band_solve(ab, kl, ku, b):
    # column-oriented substitutions: the updates of one column are independent (no FMA chain)
    n = ab.shape[0]
    for kk in range(n):
        bk = b[kk]
        if bk != 0.0:
            for i in range(kk + 1, min(n - 1, kk + kl) + 1):
                b[i] -= ab[kk, ku + i - kk] * bk
    for jj in range(n - 1, -1, -1):
        bj = b[jj] / ab[jj, ku]
        b[jj] = bj
        if bj != 0.0:
            for i in range(max(0, jj - ku), jj):
                b[i] -= ab[jj, ku + i - jj] * bj


@nb.njit(cache=True)
def ce_wnorm(x, yref1, yref2, rtol, atol):
    s = 0.0
    n = x.shape[0]
    for k in range(n):
        sc = atol + rtol * max(abs(yref1[k]), abs(yref2[k]))
        e = x[k] / sc
        s += e * e
    return math.sqrt(s / n)


# ------------------------------------------------------------------ variable-step BDF2
@nb.njit(cache=True)
def ce_factor(yJ, gJ, N, nv, bc, dz, Oh, hB, par, pos, kl, ku, ab, rows, cols, vals, fw, P, dPm, dPc, dPp, hw):
    """LU of gJ I - J(yJ) into ab; False if the state is invalid or a pivot vanishes."""
    nnz = ce_jac(yJ, N, nv, bc, dz, Oh, hB, par, rows, cols, vals, P, dPm, dPc, dPp, hw)
    if nnz < 0:
        return False
    ce_band_assemble(rows, cols, vals, nnz, pos, kl, ku, -1.0, gJ, ab)
    return ce_band_lu(ab, kl, ku)


@nb.njit(cache=True)
def ce_bdf2(yn, ym1, yJ, tinfo, iinfo, N, nv, bc, dz, Oh, hB, par, pos, kl, ku,
            t_end, t_snap, max_steps, rtol, atol, dt_fixed, steady_tol, newton_tol, diag_out):
    """Advance by accepted steps of variable-step BDF2 (BDF1 for the very first step).

    Simplified Newton: the LU of gJ I - J(yJ) is reused over iterations and steps while the BDF
    coefficient a0/dt stays within 30% of gJ and Newton converges fast; it is rebuilt at the last
    accepted state otherwise.  (yJ, gJ) are part of the state, so a restart rebuilds the very same
    matrix and continues bit for bit.

    State (updated in place): yn (current), ym1 (previous), yJ (Jacobian state),
    tinfo = [t_n, t_{n-1}, next dt, gJ (0: none)],
    iinfo = [n_history (1: only yn valid), accepted steps, rejected steps, Newton iterations,
    factorisations].
    diag_out[k] = (t, dt, volume, free energy, kinetic, dissipation, max|v|, error norm).
    Returns (status, rows written): status 0 buffer/step limit, 1 t_end, 2 steady, 3 snapshot
    time passed, -1 step size underflow.
    """
    n = N + nv
    ab = np.zeros((n, kl + ku + 1))
    m_ = 5 * N + 14 * nv + 8
    rows = np.zeros(m_, dtype=np.int64)
    cols = np.zeros(m_, dtype=np.int64)
    vals = np.zeros(m_)
    P = np.zeros(N)
    dPm = np.zeros(N)
    dPc = np.zeros(N)
    dPp = np.zeros(N)
    hw = np.zeros(N)
    fn = np.zeros(n)
    fy = np.zeros(n)
    fw = np.zeros(n)
    y = np.zeros(n)
    yp = np.zeros(n)
    bp = np.zeros(n)
    lte = np.zeros(n)
    dg = np.zeros(5)
    if not ce_rhs(yn, N, nv, bc, dz, Oh, hB, par, fn, P, dPm, dPc, dPp, hw):
        return -1, 0
    if tinfo[3] > 0.0:
        if not ce_factor(yJ, tinfo[3], N, nv, bc, dz, Oh, hB, par, pos, kl, ku, ab, rows, cols, vals, fw,
                         P, dPm, dPc, dPp, hw):
            tinfo[3] = 0.0
    written = 0
    eps = 2.220446049250313e-16
    while True:
        tn = tinfo[0]
        if tn >= t_end * (1.0 - 4.0 * eps) - 1e-300:
            return 1, written
        if written >= max_steps or written >= diag_out.shape[0]:
            return 0, written
        h = tinfo[2]
        if dt_fixed > 0.0:
            h = dt_fixed
        if tn + h > t_end or tn + 1.05 * h >= t_end:
            h = t_end - tn
        if h < 1e-14 * max(1.0, abs(tn)):
            return -1, written
        first = iinfo[0] < 2
        if first:
            a0 = 1.0
            a1 = -1.0
            a2 = 0.0
            for kk in range(n):
                yp[kk] = yn[kk] + h * fn[kk]
            Cfac = 0.0
        else:
            h1 = tn - tinfo[1]
            w = h / h1
            a0 = (1.0 + 2.0 * w) / (1.0 + w)
            a1 = -(1.0 + w)
            a2 = w * w / (1.0 + w)
            # Hermite predictor through y_{n-1}, y_n with slope f_n; its error is h^2 (h+h1)/6 y'''
            for kk in range(n):
                cc = (ym1[kk] - yn[kk] + h1 * fn[kk]) / (h1 * h1)
                yp[kk] = yn[kk] + h * fn[kk] + h * h * cc
            Cp = h * h * (h + h1) / 6.0
            r3 = (a1 * (-h) ** 3 + a2 * (-(h + h1)) ** 3) / 6.0
            Cb = r3 / a0
            Cfac = Cb / (Cp - Cb)
        c = a0 / h
        fresh = False
        gJ = tinfo[3]
        if gJ <= 0.0 or abs(c / gJ - 1.0) > 0.3:
            for kk in range(n):
                yJ[kk] = yn[kk]
            tinfo[3] = c
            iinfo[4] += 1
            fresh = True
            if not ce_factor(yJ, c, N, nv, bc, dz, Oh, hB, par, pos, kl, ku, ab, rows, cols, vals, fw,
                             P, dPm, dPc, dPp, hw):
                tinfo[3] = 0.0
                iinfo[2] += 1
                if dt_fixed > 0.0:
                    return -1, written
                tinfo[2] = 0.25 * h
                continue
        for kk in range(n):
            y[kk] = yp[kk]
        converged = False
        dprev = 0.0
        for it in range(10):
            iinfo[3] += 1
            if not ce_rhs(y, N, nv, bc, dz, Oh, hB, par, fy, P, dPm, dPc, dPp, hw):
                break
            for kk in range(n):
                bp[pos[kk]] = -((a0 * y[kk] + a1 * yn[kk] + a2 * ym1[kk]) / h - fy[kk])
            ce_band_solve(ab, kl, ku, bp)
            dmax = 0.0
            ymax = 0.0
            for kk in range(n):
                d = bp[pos[kk]]
                lte[kk] = d
                y[kk] += d
                dmax = max(dmax, abs(d))
                ymax = max(ymax, abs(y[kk]))
            dn = ce_wnorm(lte, y, yn, rtol, atol)
            if not math.isfinite(dn):
                break
            if dmax <= 8.0 * eps * ymax:
                converged = True
                break
            if it == 0:
                if dn <= 0.1 * newton_tol:
                    converged = True
                    break
            else:
                rate = dn / dprev
                if rate >= 0.8:
                    break
                if rate / (1.0 - rate) * dn <= newton_tol:
                    converged = True
                    break
            dprev = dn
        if converged:
            # The scheme conserves sum(A) exactly; the linear solves (with a reused LU) only up to
            # their round-off, which would accumulate over 1e4+ steps: remove it uniformly.
            s1 = 0.0
            s0 = 0.0
            for kk in range(N):
                s1 += y[kk]
                s0 += yn[kk]
            corr = (s1 - s0) / N
            for kk in range(N):
                y[kk] -= corr
            converged = ce_rhs(y, N, nv, bc, dz, Oh, hB, par, fy, P, dPm, dPc, dPp, hw)
        if not converged:
            if not fresh:
                tinfo[3] = 0.0  # stale Jacobian: rebuild it and retry the same step
                continue
            iinfo[2] += 1
            if dt_fixed > 0.0:
                return -1, written
            tinfo[2] = 0.25 * h
            tinfo[3] = 0.0
            continue
        if first:
            for kk in range(n):
                lte[kk] = 0.5 * h * (fy[kk] - fn[kk])
            order = 1.0
        else:
            for kk in range(n):
                lte[kk] = Cfac * (y[kk] - yp[kk])
            order = 2.0
        err = ce_wnorm(lte, y, yn, rtol, atol)
        if dt_fixed <= 0.0 and not (err <= 1.0):
            iinfo[2] += 1
            fac = 0.2 if not math.isfinite(err) else max(0.2, 0.9 * err ** (-1.0 / (order + 1.0)))
            tinfo[2] = h * min(fac, 0.9)
            continue
        # accept
        for kk in range(n):
            ym1[kk] = yn[kk]
            yn[kk] = y[kk]
            fn[kk] = fy[kk]
        tinfo[1] = tn
        tinfo[0] = tn + h
        if tn + h >= t_end * (1.0 - 4.0 * eps) and tn + h > t_end - 1e-12 * h:
            tinfo[0] = t_end
        iinfo[0] = 2
        iinfo[1] += 1
        if it >= 3:
            tinfo[3] = 0.0  # slow Newton convergence: refresh the Jacobian at the next step
        if dt_fixed <= 0.0:
            fac = 5.0 if err == 0.0 else min(2.0, max(0.2, 0.9 * err ** (-1.0 / (order + 1.0))))
            if 1.0 < fac < 1.2:
                fac = 1.0  # keep the factorisation: small step changes gain little
            tinfo[2] = h * fac
        else:
            tinfo[2] = dt_fixed
        ce_diagnostics(yn, N, nv, bc, dz, Oh, hB, par, dg)
        diag_out[written, 0] = tinfo[0]
        diag_out[written, 1] = h
        for q in range(5):
            diag_out[written, 2 + q] = dg[q]
        diag_out[written, 7] = err
        written += 1
        vmax = dg[4]
        amax = 0.0
        for kk in range(N, n):
            amax = max(amax, abs(fn[kk]))
        if vmax < steady_tol and amax < steady_tol:
            return 2, written
        if tinfo[0] >= t_snap:
            return 3, written
