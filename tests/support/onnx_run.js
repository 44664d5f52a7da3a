// Runs an ONNX model with onnxruntime-node on float32 observations, for the export tests:
//   node onnx_run.js MODEL OBS_FILE NUM_OBS OUT_FILE   (raw little-endian float32, row-major [batch, dim])
// prints {"inputs", "outputs", "dims"} of the session and its "actions" output as JSON
const fs = require('fs');
const ort = require('onnxruntime-node');

(async () => {
  const [model, obsFile, numObs, outFile] = process.argv.slice(2);
  const n = parseInt(numObs, 10);
  const raw = fs.readFileSync(obsFile);
  const obs = new Float32Array(raw.buffer.slice(raw.byteOffset, raw.byteOffset + raw.length));
  const session = await ort.InferenceSession.create(model, { executionProviders: ['cpu'] });
  const result = await session.run({ obs: new ort.Tensor('float32', obs, [obs.length / n, n]) });
  const a = result.actions;
  fs.writeFileSync(outFile, Buffer.from(a.data.buffer, a.data.byteOffset, a.data.byteLength));
  console.log(JSON.stringify({ inputs: session.inputNames, outputs: session.outputNames, dims: a.dims }));
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
