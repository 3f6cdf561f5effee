/**
 * `npm run tess -- <command> [flags]`: the tessellation core from the command line, for course
 * scripts. Output goes to stdout; bad arguments print one line to stderr and exit with status 2.
 *
 * To add a command, write a CliCommand (see args.ts) in its own file and add one line to COMMANDS.
 */
import { pathToFileURL } from 'node:url';
import { TessInputError } from '../tess/core/errors.ts';
import { type CliCommand, type CliIo, CliUsageError, EXIT_USAGE } from './args.ts';
import { curveCommand } from './curve-command.ts';
import { renderCommand } from './render-command.ts';
import { surfaceCommand } from './surface-command.ts';

/**
 * The dispatch table: command name -> command. A Map, so no Object member ("constructor",
 * "__proto__", "toString"...) can be taken for a command.
 */
export const COMMANDS: ReadonlyMap<string, CliCommand> = new Map([
  ['curve', curveCommand],
  ['surface', surfaceCommand],
  ['render', renderCommand],
]);

function helpText(): string {
  const lines = ['usage: npm run tess -- <command> [flags]', '', 'commands:'];
  for (const [name, command] of COMMANDS) lines.push(`  ${name.padEnd(10)} ${command.summary}`);
  lines.push('', 'npm run tess -- <command> --help shows its flags.');
  return lines.join('\n');
}

/**
 * Runs one command line and returns the exit status: 0 done, 2 bad arguments (one line on stderr),
 * 1 an unexpected failure (a bug: the stack goes to stderr).
 */
export async function runTess(argv: readonly string[], io: CliIo, stderr: (text: string) => void): Promise<number> {
  const [name, ...rest] = argv;
  if (name === undefined) {
    stderr(`tess: give a command: ${[...COMMANDS.keys()].join(', ')} (npm run tess -- --help lists them)\n`);
    return EXIT_USAGE;
  }
  if (name === '--help' || name === '-h') {
    io.stdout(`${helpText()}\n`);
    return 0;
  }
  const command = COMMANDS.get(name);
  if (command === undefined) {
    stderr(`tess: unknown command "${name}" (commands: ${[...COMMANDS.keys()].join(', ')})\n`);
    return EXIT_USAGE;
  }
  if (rest.includes('--help') || rest.includes('-h')) {
    io.stdout(`usage: npm run tess -- ${command.usage}\n`);
    return 0;
  }
  try {
    await command.run(rest, { stderr, ...io });
    return 0;
  } catch (error) {
    if (error instanceof CliUsageError || error instanceof TessInputError) {
      // one line, whatever the message holds
      stderr(`tess ${name}: ${error.message.replace(/\s*\n\s*/g, ' ')}\n`);
      return EXIT_USAGE;
    }
    stderr(
      `tess ${name}: unexpected failure (a bug)\n${error instanceof Error ? (error.stack ?? error.message) : String(error)}\n`,
    );
    return 1;
  }
}

const isEntryPoint = process.argv[1] !== undefined && import.meta.url === pathToFileURL(process.argv[1]).href;
if (isEntryPoint) {
  const status = await runTess(process.argv.slice(2), { stdout: (text) => process.stdout.write(text) }, (text) =>
    process.stderr.write(text),
  );
  process.exitCode = status;
}
