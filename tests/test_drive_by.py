"""The drive-by study: ETDM's roughness noise against Monte Carlo, the bridge in the mean."""

import numpy as np

from vbi import studies


def test_drive_by_noise_and_signal():
    s = studies.drive_by_study(n_samples=60, dt=0.01, rng=1)
    name = studies.DRIVE_BY_OUTPUT
    for label in ("intact", "damaged"):
        sd, mc = s.stats[label].std[name], s.monte_carlo[label].std[name]
        on = s.on_span
        # Monte Carlo's std within 4 standard errors of ETDM's, over the crossing of the span
        rel = np.abs(mc[on] - sd[on]) / sd[on]
        assert np.median(rel) < 4 / np.sqrt(2 * 59) and rel.max() < 0.5
    assert s.frequencies["damaged"][0] < s.frequencies["intact"][0]
    # the mean's spectrum peaks at the bridge's f1 (within the frequency resolution 1/T)
    f = s.spectrum_frequency
    df = f[1]
    for label in ("intact", "damaged"):
        band = (f > 1.5) & (f < 5.0)
        peak = f[band][np.argmax(s.mean_spectrum[label][band])]
        assert abs(peak - s.frequencies[label][0]) <= df
    assert 0 < s.signal_to_noise["intact"] < 1 and 0 < s.damage_to_noise < 1
