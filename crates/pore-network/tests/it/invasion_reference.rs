//! The fast invasion (ranked front queue, reverse-time union-find trapping) against a direct
//! transcription of the rule: at every step scan all throats for the front throat of lowest
//! (entry pressure, throat index) whose water pore still reaches a water outlet pore (a search
//! per step, O(N²)), on small random lattices and every stop rule.

use pore_network::{Injection, Invasion, InvasionOptions, Network, SquareLattice, StopAt, invade};
use proptest::prelude::*;

/// Water pores connected to a water outlet pore through water.
fn reaches_outlet(net: &Network, gas: &[bool]) -> Vec<bool> {
    let mut seen = vec![false; net.pore_count()];
    let mut stack: Vec<usize> = net.data().outlet.iter().copied().filter(|&p| !gas[p]).collect();
    for &p in &stack {
        seen[p] = true;
    }
    while let Some(p) = stack.pop() {
        for (_, q) in net.neighbours(p) {
            if !gas[q] && !seen[q] {
                seen[q] = true;
                stack.push(q);
            }
        }
    }
    seen
}

/// (pore, throat) steps, final gas state and breakthrough step of the direct rule.
fn direct(
    net: &Network,
    options: InvasionOptions,
) -> (Vec<(usize, usize)>, Vec<bool>, Option<usize>) {
    let n = net.pore_count();
    let mut gas = vec![false; n];
    for &p in &net.data().inlet {
        gas[p] = true;
    }
    let total: f64 = net.data().pore_volume.iter().sum();
    let mut volume: f64 = net.data().inlet.iter().map(|&p| net.volume(p)).sum();
    let mut steps = Vec::new();
    let mut breakthrough = net.data().inlet.iter().any(|&p| net.is_outlet(p)).then_some(0);
    if breakthrough.is_some() && options.stop == StopAt::Breakthrough {
        return (steps, gas, breakthrough);
    }
    loop {
        let open = if options.trapping { reaches_outlet(net, &gas) } else { vec![true; n] };
        let mut best: Option<(u64, usize, usize)> = None;
        for t in 0..net.throat_count() {
            let (a, b) = net.throat_pores(t);
            let pore = match (gas[a], gas[b]) {
                (true, false) => b,
                (false, true) => a,
                _ => continue,
            };
            let key = (net.entry_pressure(t).to_bits(), t, pore);
            if open[pore] && best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                best = Some(key);
            }
        }
        let Some((_, throat, pore)) = best else { break };
        if let StopAt::Saturation(target) = options.stop
            && volume / total >= target
        {
            break;
        }
        gas[pore] = true;
        volume += net.volume(pore);
        steps.push((pore, throat));
        if net.is_outlet(pore) && breakthrough.is_none() {
            breakthrough = Some(steps.len());
            if options.stop == StopAt::Breakthrough {
                break;
            }
        }
    }
    (steps, gas, breakthrough)
}

fn trapped_of(net: &Network, gas: &[bool]) -> Vec<Vec<usize>> {
    let open = reaches_outlet(net, gas);
    let mut cluster = vec![usize::MAX; net.pore_count()];
    let mut clusters: Vec<Vec<usize>> = Vec::new();
    for p in 0..net.pore_count() {
        if gas[p] || open[p] || cluster[p] != usize::MAX {
            continue;
        }
        let mut members = vec![p];
        cluster[p] = clusters.len();
        let mut k = 0;
        while k < members.len() {
            for (_, q) in net.neighbours(members[k]) {
                if !gas[q] && cluster[q] == usize::MAX {
                    cluster[q] = clusters.len();
                    members.push(q);
                }
            }
            k += 1;
        }
        members.sort_unstable();
        clusters.push(members);
    }
    clusters.sort_unstable_by_key(|c| c[0]);
    clusters
}

fn check(net: &Network, options: InvasionOptions) -> Result<(), TestCaseError> {
    let fast: Invasion = invade(net, options).unwrap();
    let (steps, gas, breakthrough) = direct(net, options);
    let order: Vec<(usize, usize)> = fast.steps.iter().map(|s| (s.pore, s.throat)).collect();
    prop_assert_eq!(&order, &steps);
    prop_assert!(fast.steps.iter().enumerate().all(|(k, s)| s.step == k + 1
        && s.entry_pressure.to_bits() == net.entry_pressure(s.throat).to_bits()));
    for (p, &g) in gas.iter().enumerate() {
        prop_assert_eq!(fast.is_invaded(p), g);
    }
    let fast_breakthrough = fast.breakthrough;
    let expected = breakthrough.filter(|&b| b <= steps.len());
    prop_assert_eq!(fast_breakthrough, expected);
    let mut clusters = fast.trapped_clusters.clone();
    clusters.sort_unstable_by_key(|c| c[0]);
    prop_assert_eq!(clusters, trapped_of(net, &gas));
    prop_assert_eq!(fast.capillary_pressure_saturation.len(), steps.len() + 1);
    Ok(())
}

fn stop() -> impl Strategy<Value = StopAt> {
    prop_oneof![
        Just(StopAt::Breakthrough),
        Just(StopAt::All),
        (0.0f64..1.0).prop_map(StopAt::Saturation)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn fast_invasion_equals_the_direct_rule(
        size in 3usize..14,
        seed in 0u64..10_000,
        lambda in 0.05f64..0.95,
        levels in prop_oneof![Just(0u32), 1u32..4],
        centre: bool,
        trapping: bool,
        stop in stop(),
    ) {
        let inj = if centre { Injection::Centre } else { Injection::Face };
        let net = SquareLattice::report(size, lambda, inj).build(seed).unwrap();
        // `levels` > 0 rounds the apertures to that many values: ties in entry pressure.
        let net = if levels == 0 {
            net
        } else {
            let mut data = net.data().clone();
            let step = 2.0 * lambda * 0.1e-6 / f64::from(levels);
            data.throat_aperture.iter_mut().for_each(|r| *r = 0.1e-6 * (1.0 - lambda) + step * ((*r - 0.1e-6 * (1.0 - lambda)) / step).ceil().max(1.0));
            Network::new(data).unwrap()
        };
        check(&net, InvasionOptions { trapping, stop })?;
    }
}
