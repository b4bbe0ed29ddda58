// Waiting for MAVLink messages in the ground-station tests: waitFor resolves with the first NAME message
// for which pred holds within `seconds` of wall clock, else calls fail; deliver hands every decoded message in.
'use strict';

function makeWaiters(fail) {
  const waiters = [];
  return {
    deliver(name, m) {
      for (let i = waiters.length - 1; i >= 0; --i) {
        if (waiters[i].name === name && waiters[i].pred(m)) {
          const w = waiters.splice(i, 1)[0];
          clearTimeout(w.timer);
          w.resolve(m);
        }
      }
    },
    waitFor(name, pred, seconds, what) {
      return new Promise((resolve) => {
        const w = { name, pred, resolve };
        w.timer = setTimeout(() => fail(`${what}: no ${name} within ${seconds} s`), seconds * 1000);
        waiters.push(w);
      });
    },
  };
}

module.exports = { makeWaiters };
