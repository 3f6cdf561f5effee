/**
 * Two ways to run `npm run tess` in tests: in-process through runTess (milliseconds, for almost
 * every case) and as the real process (half a second and more, for a few smoke tests of the entry
 * point: argv, exit status, streams, signals).
 */
import { spawn, spawnSync, type ChildProcess } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { runTess } from '../../../src/cli/tess.ts';

export interface CliRun {
  status: number | null;
  stdout: string;
  stderr: string;
}

const root = fileURLToPath(new URL('../../..', import.meta.url));

/** runTess with captured stdout and stderr. */
export async function runCli(...args: string[]): Promise<CliRun> {
  let stdout = '';
  let stderr = '';
  const status = await runTess(args, { stdout: (t) => (stdout += t) }, (t) => (stderr += t));
  return { status, stdout, stderr };
}

/** The real entry point, `node --import tsx src/cli/tess.ts ...`, to its end. */
export function spawnCli(...args: string[]): CliRun {
  const r = spawnSync(process.execPath, ['--import', 'tsx', 'src/cli/tess.ts', ...args], {
    cwd: root,
    encoding: 'utf8',
  });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** The real entry point, started and left running (for signal tests). */
export function startCli(...args: string[]): ChildProcess {
  return spawn(process.execPath, ['--import', 'tsx', 'src/cli/tess.ts', ...args], {
    cwd: root,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
}

/** stderr without the progress lines a slow (loaded) machine may add: what remains is a problem. */
export function problems(stderr: string): string[] {
  return stderr.split('\n').filter((line) => line !== '' && !/^tess \w+: .* \(\d+\.\d s\)$/.test(line));
}
