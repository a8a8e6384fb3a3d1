// The hosts' site the host tests drive (build.sh's build_hosts lays it out under
// HOSTS_ROOT, by default target/inloop-build/hosts): found, checked, and made the
// harness's WEB_ROOT. Import it before harness.mjs, which reads WEB_ROOT when loaded.

import { existsSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
/** The cargo target directory the build wrote into. */
export const target = process.env.CARGO_TARGET_DIR ? resolve(process.env.CARGO_TARGET_DIR) : resolve(here, "../../target");
/** The hosts' site: plain/, book/, anywidget/ and the widgets' files as inloop/. */
export const HOSTS = resolve(process.env.HOSTS_ROOT || join(target, "inloop-build", "hosts"));
if (!existsSync(join(HOSTS, "inloop", "inloop.mjs"))) {
  throw new Error(`no hosts' site at ${HOSTS}: run ./build.sh test --only browser (its build_hosts step) or set HOSTS_ROOT`);
}
process.env.WEB_ROOT = HOSTS;
