// HOBOS report page, first script: every error the page meets (an uncaught exception, a
// rejected promise, a console.error) is listed at the top of the page, so that the reader
// sees what went wrong and tests can read it from the DOM (ul#page-errors, and the count in
// <html data-errors>).
(() => {
  const errors = [];
  const show = () => {
    if (!document.body) return;
    let list = document.getElementById('page-errors');
    if (!list) {
      list = document.createElement('ul');
      list.id = 'page-errors';
      document.body.prepend(list);
    }
    list.replaceChildren(...errors.map((text) => {
      const item = document.createElement('li');
      item.textContent = text;
      return item;
    }));
  };
  const record = (text) => {
    errors.push(String(text));
    document.documentElement.dataset.errors = String(errors.length);
    show();
  };
  document.documentElement.dataset.errors = '0';
  window.addEventListener('error', (event) => {
    record(event.error && event.error.stack ? event.error.stack : event.message);
  });
  window.addEventListener('unhandledrejection', (event) => {
    const reason = event.reason;
    record(reason && reason.stack ? reason.stack : 'unhandled rejection: ' + reason);
  });
  const consoleError = console.error.bind(console);
  console.error = (...args) => {
    record(args.map(String).join(' '));
    consoleError(...args);
  };
  document.addEventListener('DOMContentLoaded', show);
})();
