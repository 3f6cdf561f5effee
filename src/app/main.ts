import 'katex/dist/katex.min.css';
import './styles.css';
import { LESSONS, loadLessonHtml } from 'virtual:lessons';
import { startApp } from './app.ts';

startApp(LESSONS, loadLessonHtml);
