import 'katex/dist/katex.min.css';
import './styles.css';
import { LESSONS, loadLessonHtml, loadLessonNotes } from 'virtual:lessons';
import { startApp } from './app.ts';

startApp(LESSONS, { html: loadLessonHtml, notes: loadLessonNotes });
