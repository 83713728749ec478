#!/usr/bin/python3
"""Error against samples for each sampler of the path tracer.

Renders a scene (scenes/cornell-box.json unless told) with --integrator path
through the `penumbra` program of a build tree, once at --reference-spp with
the stratified sampler and another seed (the reference of the same
estimator), then with every sampler at each spp, and writes a markdown table:
RMSE against the reference, the slope of log RMSE against log spp (-0.5 is
Monte Carlo's rate), and the render's seconds per sample.

  tools/studies/samplers.py --build build-test                    # 128x128, spp 16..1024
  tools/studies/samplers.py --build build-test --out bench/samplers_run.md

The reference's own noise inflates every RMSE by sqrt(1 + MSE_ref / MSE):
the table gives MSE_ref's estimate (the stratified 1024-spp MSE scaled by
1024 / reference spp) so that the inflation can be read off.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from stats_json import flatten, read_pfm  # noqa: E402

SAMPLERS = ['independent', 'stratified', 'sobol']


def render(args, folder, sampler, spp, seed):
    out = os.path.join(folder, f'{sampler}-{spp}-{seed}.pfm')
    stats = out + '.json'
    command = [os.path.join(args.build, 'tools', 'penumbra'), 'render', args.scene, '-o', out, '--stats', stats,
               '--integrator', 'path', '--sampler', sampler, '--spp', str(spp), '--seed', str(seed),
               '--threads', str(args.threads), '--set', f'camera.resolution=[{args.size},{args.size}]', '-q']
    subprocess.run(command, check=True)
    with open(stats) as f:
        figures = flatten(json.load(f))
    return read_pfm(out).astype(np.float64), float(figures['render.seconds'])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument('--build', default=os.path.join(root, 'build'))
    parser.add_argument('--scene', default=os.path.join(root, 'scenes', 'cornell-box.json'))
    parser.add_argument('--size', type=int, default=128)
    parser.add_argument('--spp', type=int, nargs='+', default=[16, 64, 256, 1024])
    parser.add_argument('--reference-spp', type=int, default=16384)
    parser.add_argument('--threads', type=int, default=2)
    parser.add_argument('--reference', help='the reference PFM: read if it exists (from an earlier run with the '
                        'same scene, size and --reference-spp), else rendered and kept there')
    parser.add_argument('--out', help='markdown table to write (default: print)')
    args = parser.parse_args()

    lines = []
    with tempfile.TemporaryDirectory() as folder:
        start = time.time()
        if args.reference and os.path.exists(args.reference):
            reference = read_pfm(args.reference).astype(np.float64)
            lines.append(f'reference: {args.reference} (stratified, {args.reference_spp} spp, seed 9001)')
        else:
            reference, ref_seconds = render(args, folder, 'stratified', args.reference_spp, 9001)
            if args.reference:
                shutil.copyfile(os.path.join(folder, f'stratified-{args.reference_spp}-9001.pfm'), args.reference)
            lines.append(f'reference: stratified, {args.reference_spp} spp, seed 9001, {ref_seconds:.1f} s')
        lines.append('')
        lines.append('| sampler | ' + ' | '.join(f'RMSE {s} spp' for s in args.spp) +
                     ' | slope | µs per sample (at each spp) |')
        lines.append('|---' * (len(args.spp) + 3) + '|')
        mse_stratified_last = None
        for sampler in SAMPLERS:
            rmses, per_sample = [], []
            for spp in args.spp:
                image, seconds = render(args, folder, sampler, spp, 1)
                rmses.append(math.sqrt(float(np.mean((image - reference) ** 2))))
                per_sample.append(seconds / (args.size * args.size * spp) * 1e6)
            slope = np.polyfit(np.log(args.spp), np.log(rmses), 1)[0]
            if sampler == 'stratified':
                mse_stratified_last = rmses[-1] ** 2
            lines.append(f'| {sampler} | ' + ' | '.join(f'{r:.5f}' for r in rmses) + f' | {slope:.3f} | ' +
                         ', '.join(f'{t:.2f}' for t in per_sample) + ' |')
        ref_mse = mse_stratified_last * args.spp[-1] / args.reference_spp
        lines.append('')
        lines.append(f'estimated reference MSE: {ref_mse:.3g} (RMSE {math.sqrt(ref_mse):.5f}); '
                     f'total {time.time() - start:.0f} s')
    text = '\n'.join(lines) + '\n'
    if args.out:
        with open(args.out, 'w') as f:
            f.write(text)
    print(text, end='')


if __name__ == '__main__':
    main()
