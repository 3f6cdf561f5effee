/**
 * Output files that are whole or absent. The text goes to a temporary file beside the target (same
 * folder, so the rename is atomic), which is renamed over the target only when every chunk is
 * written. A failure, Ctrl-C (SIGINT) or SIGTERM removes the temporary file: a failed or
 * interrupted run leaves nothing, and never a truncated mesh under the target's name.
 */
import { accessSync, closeSync, constants, openSync, renameSync, statSync, unlinkSync, writeSync } from 'node:fs';
import { basename, dirname, join } from 'node:path';
import { CliUsageError } from './args.ts';

/**
 * Checks before the work starts that `path` can be written: its folder exists and is writable and
 * it is not a folder itself. A long job then does not fail only at its end.
 */
export function requireWritableTarget(flag: string, path: string): void {
  const folder = dirname(path);
  try {
    if (!statSync(folder).isDirectory()) throw new CliUsageError(`--${flag} "${path}": ${folder} is not a folder`);
    accessSync(folder, constants.W_OK);
  } catch (error) {
    if (error instanceof CliUsageError) throw error;
    throw new CliUsageError(
      `--${flag} "${path}" cannot be written (${(error as { code?: string }).code ?? 'error'} on its folder)`,
    );
  }
  let isFolder = false;
  try {
    isFolder = statSync(path).isDirectory();
  } catch {
    // absent: fine
  }
  if (isFolder) throw new CliUsageError(`--${flag} "${path}" is a folder; give a file name`);
}

/** Yields to the event loop so a pending SIGINT/SIGTERM handler runs between chunks. */
function turn(): Promise<void> {
  return new Promise((resolve) => setImmediate(resolve));
}

/**
 * Writes the chunks to `path` atomically (see the header). `onProgress(bytes)` hears after each
 * chunk. Write errors become a one-line CliUsageError naming `flag`.
 */
export async function writeFileAtomically(
  flag: string,
  path: string,
  chunks: Iterable<string>,
  onProgress?: (bytes: number) => void,
): Promise<void> {
  const temporary = join(dirname(path), `.${basename(path)}.${process.pid}.${Date.now().toString(36)}.tmp`);
  let fd: number | null = null;
  const cleanUp = (): void => {
    if (fd !== null) {
      try {
        closeSync(fd);
      } catch {
        // already closed
      }
      fd = null;
    }
    try {
      unlinkSync(temporary);
    } catch {
      // never created, or gone
    }
  };
  // On a signal: remove the partial file, then die of the signal as if no handler were installed.
  const onSignal = (signal: NodeJS.Signals): void => {
    cleanUp();
    process.off('SIGINT', onSignal);
    process.off('SIGTERM', onSignal);
    process.kill(process.pid, signal);
  };
  process.on('SIGINT', onSignal);
  process.on('SIGTERM', onSignal);
  try {
    fd = openSync(temporary, 'wx');
    let bytes = 0;
    for (const chunk of chunks) {
      const buffer = Buffer.from(chunk, 'utf8');
      let offset = 0;
      while (offset < buffer.length) offset += writeSync(fd, buffer, offset, buffer.length - offset);
      bytes += buffer.length;
      onProgress?.(bytes);
      await turn();
    }
    closeSync(fd);
    fd = null;
    renameSync(temporary, path);
  } catch (error) {
    cleanUp();
    if (error instanceof CliUsageError) throw error;
    const code = (error as { code?: string }).code;
    if (code !== undefined) throw new CliUsageError(`--${flag} "${path}" cannot be written (${code})`);
    throw error;
  } finally {
    process.off('SIGINT', onSignal);
    process.off('SIGTERM', onSignal);
  }
}
