// Reads a .simularium file with the Simularium viewer's own code (@aics/simularium-viewer): its file
// loader (loadSimulariumFile -> JsonFileReader), the version handler it runs on the trajectory info, the
// frame parser (parseVisDataMessage) and its agent reader (getAgentDataFromBuffer), and its plot data.
// Prints one line: TUBULE frames=N agents=a,b,... fibers=f,... spheres=s,... types=... plots=...
// Usage: node --import ./register.mjs read_simularium.mjs FILE
import { readFileSync } from "node:fs";

const base = "./node_modules/@aics/simularium-viewer/es/";
const { loadSimulariumFile, getAgentDataFromBuffer, getNextAgentOffset } = await import(base + "util.js");
const { updateTrajectoryFileInfoFormat } = await import(base + "simularium/versionHandlers.js");
const { parseVisDataMessage } = await import(base + "simularium/VisDataParse.js");
const { AGENT_HEADER_SIZE } = await import(base + "constants.js");

const file = process.argv[2];
const reader = await loadSimulariumFile(new Blob([readFileSync(file)]));
const errors = [];
const info = updateTrajectoryFileInfoFormat(reader.getTrajectoryFileInfo(), (e) => errors.push(e.message));
if (errors.length) throw new Error("trajectory info: " + errors.join("; "));
const frames = reader.getNumFrames();
const agents = [], fibers = [], spheres = [], badTypes = new Set();
let oddFibers = 0;
for (let k = 0; k < frames; ++k) {
  const frame = reader.getFrame(k);
  const cached = parseVisDataMessage({ bundleData: [frame] });
  const view = new Float32Array(cached.data);
  let offset = AGENT_HEADER_SIZE, nf = 0, ns = 0;
  for (let a = 0; a < cached.agentCount; ++a) {
    const agent = getAgentDataFromBuffer(view, offset);
    if (!(agent.type in info.typeMapping)) badTypes.add(agent.type);
    if (agent.visType === 1001) {
      ++nf;
      if (agent.subpoints.length % 3 !== 0 || agent.subpoints.length < 6) ++oddFibers;
    } else {
      ++ns;
    }
    offset = getNextAgentOffset(view, offset);
  }
  agents.push(cached.agentCount);
  fibers.push(nf);
  spheres.push(ns);
}
const plots = reader.getPlotData();
const plotText = plots
  .map((p) => `${p.data.length}x${[...new Set(p.data.map((t) => t.type + (t.mode ? "/" + t.mode : "")))].join("+")}` +
              (/time/.test(p.layout.xaxis.title) ? "@time" : ""))
  .join(";");
const names = Object.values(info.typeMapping).map((t) => t.name).join(",");
console.log(`TUBULE frames=${frames} totalSteps=${info.totalSteps} agents=${agents.join(",")} fibers=${fibers.join(",")} ` +
            `spheres=${spheres.join(",")} unknown_types=${badTypes.size} bad_fibers=${oddFibers} ` +
            `units=${info.spatialUnits.name},${info.timeUnits.name} camera=${info.cameraDefault ? "yes" : "no"} ` +
            `types=${names} plots=${plotText}`);
