// An emulated Quest 3 with tracked hands (Meta's iwer), for the tests and for trying the XR mode in a
// desktop browser: open the page with #emulate=quest3 and script window.ahead.xrDevice from the console.
// Built as its own file (dist/emulate.js) so the page loads it only when asked for.
import { XRDevice, metaQuest3 } from 'iwer';

export function install(name) {
  if (name !== 'quest3') throw new Error(`#emulate=${name}: only quest3 is emulated`);
  const device = new XRDevice(metaQuest3);
  // Chromium on 127.0.0.1 has a native navigator.xr (with no device): replace it
  device.installRuntime({ forceInstall: true });
  device.primaryInputMode = 'hand';
  return device;
}
